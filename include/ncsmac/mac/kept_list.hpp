// A list that keeps its elements' storage when cleared, for the lists a runtime's long-lived
// MacActions refills after every MAC call: its frames (FrameList, MacActions::transmit) and the
// updates a gateway delivers (UpdateList, MacActions::deliver). A std::vector would free each
// data frame's or update's state on clear() and allocate it again for the next one; this list
// hands out its kept elements again, so a MAC that fills the element add() gives it
// (DataFrameSequencer::fill) and push_back, which assigns into it, reuse that storage.
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

#include "ncsmac/mac/frame.hpp"

namespace ncsmac::mac {

// How a kept element takes a new value: copy assignment, which reuses the element's storage;
// an update by assign_data, which copies a one-entry state without a call to memmove.
template <typename T>
void assign_kept(T& to, const T& from) {
  to = from;
}
inline void assign_kept(Data& to, const Data& from) { assign_data(to, from); }

template <typename T>
class KeptList {
 public:
  using value_type = T;
  using iterator = typename std::vector<T>::iterator;
  using const_iterator = typename std::vector<T>::const_iterator;

  // Appends an element for the caller to overwrite whole: it still holds a value of an earlier
  // call (or a default T), whose storage an assignment reuses.
  T& add() {
    if (size_ == storage_.size()) storage_.emplace_back();
    return storage_[size_++];
  }
  void push_back(const T& value) { assign_kept(add(), value); }
  void push_back(T&& value) { add() = std::move(value); }
  // Empties the list; the elements' storage stays for the next add().
  void clear() { size_ = 0; }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T& operator[](std::size_t i) { return storage_[i]; }
  const T& operator[](std::size_t i) const { return storage_[i]; }
  const T& at(std::size_t i) const {
    if (i >= size_) throw std::out_of_range("KeptList::at: index past the list's end");
    return storage_[i];
  }
  T& front() { return storage_.front(); }
  const T& front() const { return storage_.front(); }
  T& back() { return storage_[size_ - 1]; }
  const T& back() const { return storage_[size_ - 1]; }
  iterator begin() { return storage_.begin(); }
  iterator end() { return storage_.begin() + static_cast<std::ptrdiff_t>(size_); }
  const_iterator begin() const { return storage_.begin(); }
  const_iterator end() const { return storage_.begin() + static_cast<std::ptrdiff_t>(size_); }

  friend bool operator==(const KeptList& a, const KeptList& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  std::vector<T> storage_;  // [0, size_) are the list; the rest is kept storage
  std::size_t size_ = 0;
};

using FrameList = KeptList<Frame>;
using UpdateList = KeptList<Data>;

}  // namespace ncsmac::mac
