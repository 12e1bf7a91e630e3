// A list of frames that keeps its elements' storage when cleared: MacActions::transmit, filled
// by a MAC for every frame it sends and cleared by the runtime after each call. A
// std::vector<Frame> would free each data frame's state on clear() and allocate it again for
// the next frame; a MAC that fills the element add() hands it (DataFrameSequencer::fill)
// reuses that storage, so a runtime's long-lived MacActions stops allocating per data frame.
// The same idea as UpdateList, for frames.
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

class FrameList {
 public:
  using value_type = Frame;
  using iterator = std::vector<Frame>::iterator;
  using const_iterator = std::vector<Frame>::const_iterator;

  // Appends an element for the caller to overwrite, header and payload: it still holds a
  // frame of an earlier call (or a default Frame), whose storage an assignment reuses.
  Frame& add() {
    if (size_ == storage_.size()) storage_.emplace_back();
    return storage_[size_++];
  }
  void push_back(const Frame& frame) { add() = frame; }
  void push_back(Frame&& frame) { add() = std::move(frame); }
  // Empties the list; the elements' storage stays for the next add().
  void clear() { size_ = 0; }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  Frame& operator[](std::size_t i) { return storage_[i]; }
  const Frame& operator[](std::size_t i) const { return storage_[i]; }
  const Frame& at(std::size_t i) const {
    if (i >= size_) throw std::out_of_range("FrameList::at: index past the list's end");
    return storage_[i];
  }
  Frame& front() { return storage_.front(); }
  const Frame& front() const { return storage_.front(); }
  Frame& back() { return storage_[size_ - 1]; }
  const Frame& back() const { return storage_[size_ - 1]; }
  iterator begin() { return storage_.begin(); }
  iterator end() { return storage_.begin() + static_cast<std::ptrdiff_t>(size_); }
  const_iterator begin() const { return storage_.begin(); }
  const_iterator end() const { return storage_.begin() + static_cast<std::ptrdiff_t>(size_); }

  friend bool operator==(const FrameList& a, const FrameList& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  std::vector<Frame> storage_;  // [0, size_) are the list; the rest is kept storage
  std::size_t size_ = 0;
};

}  // namespace ncsmac::mac
