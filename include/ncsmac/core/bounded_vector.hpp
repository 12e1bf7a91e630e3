// A vector of at most Capacity elements, stored inline: for fields whose length a format
// bounds (a data frame's state, a beacon's schedule), so that making, copying and destroying
// them never allocates. It holds its size and an array of Capacity elements of which only
// the first size() are ever written or read: a copy copies the used elements only, and a
// default-constructed vector leaves the array uninitialised. Growing past Capacity throws
// std::length_error, naming the capacity.
//
// The elements are trivially copyable (numbers, ids): copies are memcpy, destruction is
// trivial, and so is the destruction of the structs that hold one.
#pragma once

#include <algorithm>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <iterator>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace ncsmac {

template <typename T, std::size_t Capacity>
class BoundedVector {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_default_constructible_v<T>,
                "BoundedVector holds numbers and ids: its copies are memcpy");
  static_assert(Capacity > 0 && Capacity <= 0xFFFF'FFFFU);

 public:
  using value_type = T;
  using size_type = std::size_t;
  using difference_type = std::ptrdiff_t;
  using reference = T&;
  using const_reference = const T&;
  using pointer = T*;
  using const_pointer = const T*;
  using iterator = T*;
  using const_iterator = const T*;

  BoundedVector() noexcept {}  // empty; the array stays uninitialised
  BoundedVector(std::initializer_list<T> values) { assign(values.begin(), values.end()); }
  // `count` copies of `value` (value-initialised: 0 for numbers).
  explicit BoundedVector(size_type count) { assign(count, T{}); }
  BoundedVector(size_type count, const T& value) { assign(count, value); }
  template <std::input_iterator It>
  BoundedVector(It first, It last) {
    assign(first, last);
  }
  BoundedVector(const BoundedVector& other) noexcept { copy_from(other); }
  BoundedVector& operator=(const BoundedVector& other) noexcept {
    copy_from(other);
    return *this;
  }
  BoundedVector& operator=(std::initializer_list<T> values) {
    assign(values.begin(), values.end());
    return *this;
  }

  static constexpr size_type capacity() noexcept { return Capacity; }
  static constexpr size_type max_size() noexcept { return Capacity; }
  size_type size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }

  T* data() noexcept { return elements_; }
  const T* data() const noexcept { return elements_; }
  iterator begin() noexcept { return elements_; }
  iterator end() noexcept { return elements_ + size_; }
  const_iterator begin() const noexcept { return elements_; }
  const_iterator end() const noexcept { return elements_ + size_; }
  const_iterator cbegin() const noexcept { return begin(); }
  const_iterator cend() const noexcept { return end(); }

  // Unchecked, as std::vector's: i < size().
  T& operator[](size_type i) noexcept { return elements_[i]; }
  const T& operator[](size_type i) const noexcept { return elements_[i]; }
  T& front() noexcept { return elements_[0]; }
  const T& front() const noexcept { return elements_[0]; }
  T& back() noexcept { return elements_[size_ - 1]; }
  const T& back() const noexcept { return elements_[size_ - 1]; }
  // std::out_of_range for i ≥ size().
  const T& at(size_type i) const {
    if (i >= size_) throw_out_of_range(i);
    return elements_[i];
  }
  T& at(size_type i) {
    if (i >= size_) throw_out_of_range(i);
    return elements_[i];
  }

  void clear() noexcept { size_ = 0; }
  void push_back(const T& value) {
    if (size_ == Capacity) throw_length_error(size_type{Capacity} + 1);
    elements_[size_++] = value;
  }
  void pop_back() noexcept { --size_; }
  // New elements are value-initialised (0 for numbers), as std::vector's.
  void resize(size_type count) { resize(count, T{}); }
  void resize(size_type count, const T& value) {
    if (count > Capacity) throw_length_error(count);
    if (count > size_) std::fill(elements_ + size_, elements_ + count, value);
    size_ = static_cast<Size>(count);
  }
  void assign(size_type count, const T& value) {
    if (count > Capacity) throw_length_error(count);
    std::fill_n(elements_, count, value);
    size_ = static_cast<Size>(count);
  }
  // Throws std::length_error, leaving the vector empty, when [first, last) has more than
  // Capacity elements.
  template <std::input_iterator It>
  void assign(It first, It last) {
    size_ = 0;
    if constexpr (std::random_access_iterator<It>) {
      const auto count = static_cast<size_type>(std::distance(first, last));
      if (count > Capacity) throw_length_error(count);
      std::copy(first, last, elements_);
      size_ = static_cast<Size>(count);
    } else {
      for (; first != last; ++first) push_back(*first);
    }
  }

  friend bool operator==(const BoundedVector& a, const BoundedVector& b) noexcept {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }
  // Lexicographic, as std::vector's (a partial order for floating-point elements).
  friend auto operator<=>(const BoundedVector& a, const BoundedVector& b) noexcept {
    return std::lexicographical_compare_three_way(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  // The narrowest unsigned type that holds Capacity: a 16-entry state keeps its count in one
  // byte, a 1024-entry schedule in two.
  using Size = std::conditional_t<
      Capacity <= 0xFF, std::uint8_t,
      std::conditional_t<Capacity <= 0xFFFF, std::uint16_t, std::uint32_t>>;

  void copy_from(const BoundedVector& other) noexcept {
    size_ = other.size_;
    // One element (a scalar loop's state) without a call to memcpy: the per-sample copy.
    if (size_ == 1) {
      std::memcpy(elements_, other.elements_, sizeof(T));
    } else {
      std::memmove(elements_, other.elements_, sizeof(T) * size_);  // memmove: self-assignment
    }
  }
  [[noreturn]] static void throw_length_error(size_type count) {
    throw std::length_error("BoundedVector: " + std::to_string(count) +
                            " elements, more than its capacity of " + std::to_string(Capacity));
  }
  [[noreturn]] static void throw_out_of_range(size_type i) {
    throw std::out_of_range("BoundedVector::at: index " + std::to_string(i) + " past its end");
  }

  Size size_ = 0;
  T elements_[Capacity];  // [0, size_) are the elements; the rest is never read
};

}  // namespace ncsmac
