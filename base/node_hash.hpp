// Open-addressing hash table from packed integer node coordinates to dense node indices:
// the "fast hash tables" of the spectrally refined grid (paper §4). Insert-only; the grid is
// rebuilt rather than edited.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace meniscus {

class NodeHash {
 public:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

  void reserve(size_t n) {
    size_t cap = 16;
    while (cap < 2 * n) cap <<= 1;  // load factor <= 1/2 keeps probe chains short
    keys_.assign(cap, kEmpty);
    values_.assign(cap, -1);
    mask_ = cap - 1;
    size_ = 0;
  }
  /// Inserts key -> value; the table must have been reserved for every key.
  void insert(std::uint64_t key, int value) {
    size_t i = mix(key) & mask_;
    while (keys_[i] != kEmpty && keys_[i] != key) i = (i + 1) & mask_;
    if (keys_[i] == kEmpty) ++size_;
    keys_[i] = key;
    values_[i] = value;
  }
  /// The value of key, or -1.
  int find(std::uint64_t key) const {
    if (keys_.empty()) return -1;
    size_t i = mix(key) & mask_;
    while (keys_[i] != kEmpty) {
      if (keys_[i] == key) return values_[i];
      i = (i + 1) & mask_;
    }
    return -1;
  }
  size_t size() const { return size_; }
  size_t memory_bytes() const { return keys_.capacity() * sizeof(std::uint64_t) + values_.capacity() * sizeof(int); }

 private:
  static std::uint64_t mix(std::uint64_t k) {  // murmur3 finalizer
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    k *= 0xc4ceb9fe1a85ec53ULL;
    k ^= k >> 33;
    return k;
  }
  std::vector<std::uint64_t> keys_;
  std::vector<int> values_;
  size_t mask_ = 0, size_ = 0;
};

}  // namespace meniscus
