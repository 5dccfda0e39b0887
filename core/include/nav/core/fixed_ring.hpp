#pragma once
/// @file fixed_ring.hpp
/// The last N values pushed, newest first: a fixed array, no allocation, O(1) push. Used
/// wherever the engine keeps a short history (motion, turns, compass readings).

#include <array>
#include <cstddef>

namespace nav {

template <class T, std::size_t N>
class FixedRing {
 public:
  static_assert(N > 0, "a ring holds at least one value");
  /// Adds `v` as the newest; when full, the oldest is dropped.
  void push(const T& v) {
    head_ = (head_ + 1) % N;
    values_[head_] = v;
    if (size_ < N) ++size_;
  }
  /// The value `k` pushes ago: back(0) is the newest. Requires k < size().
  const T& back(std::size_t k) const { return values_[(head_ + N - k) % N]; }
  T& back(std::size_t k) { return values_[(head_ + N - k) % N]; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  void clear() { size_ = 0; }
  static constexpr std::size_t capacity() { return N; }

 private:
  std::array<T, N> values_{};
  std::size_t head_ = N - 1;  ///< the newest value's slot
  std::size_t size_ = 0;
};

}  // namespace nav
