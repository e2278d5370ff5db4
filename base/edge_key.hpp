// 64-bit keys of mesh edges from two 32-bit vertex indices, for hash maps and sorting.
#pragma once

#include <algorithm>
#include <cstdint>

namespace meniscus {

/// The directed edge a -> b.
inline std::uint64_t directed_edge_key(int a, int b) {
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}
/// The undirected edge {a, b}: the same key for both directions.
inline std::uint64_t edge_key(int a, int b) { return directed_edge_key(std::min(a, b), std::max(a, b)); }
inline int edge_key_first(std::uint64_t k) { return static_cast<int>(k >> 32); }
inline int edge_key_second(std::uint64_t k) { return static_cast<int>(k & 0xffffffffu); }

}  // namespace meniscus
