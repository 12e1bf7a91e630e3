// A list of status updates that keeps its elements' storage when cleared: MacActions::deliver,
// filled by a gateway for every received data frame and cleared by the runtime after each
// call. A std::vector<Data> would free each update's state on clear() and allocate it again on
// the next push_back; this list assigns into the element it kept (mac::assign_data), so a
// runtime's long-lived MacActions stops allocating per delivered frame.
#pragma once

#include <cstddef>
#include <vector>

#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

class UpdateList {
 public:
  using const_iterator = std::vector<Data>::const_iterator;

  void push_back(const Data& update) {
    if (size_ < storage_.size()) {
      assign_data(storage_[size_], update);
    } else {
      storage_.push_back(update);
    }
    ++size_;
  }
  // Empties the list; the elements' storage stays for the next push_back.
  void clear() { size_ = 0; }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const Data& operator[](std::size_t i) const { return storage_[i]; }
  const Data& front() const { return storage_.front(); }
  const_iterator begin() const { return storage_.begin(); }
  const_iterator end() const { return storage_.begin() + static_cast<std::ptrdiff_t>(size_); }

 private:
  std::vector<Data> storage_;  // [0, size_) are the list; the rest is kept storage
  std::size_t size_ = 0;
};

}  // namespace ncsmac::mac
