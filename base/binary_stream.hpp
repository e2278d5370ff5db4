// Little binary writer and reader for checkpoints (pipeline/checkpoint): values of trivially
// copyable types as their bytes, vectors and strings with a length first. The reader checks
// every length against what is left, so a truncated or corrupt file is an error, never a crash.
#pragma once

#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace meniscus {

/// 64-bit FNV-1a of bytes, optionally continuing from an earlier hash (checkpoint checksums,
/// the simulation keys' hash).
inline std::uint64_t fnv1a(std::span<const std::uint8_t> bytes, std::uint64_t h = 1469598103934665603ull) {
  for (std::uint8_t c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}
inline std::uint64_t fnv1a(std::string_view text, std::uint64_t h = 1469598103934665603ull) {
  return fnv1a(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), h);
}

class BinaryWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
    bytes_.insert(bytes_.end(), p, p + v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  template <class K, class V>
  void put_map(const std::map<K, V>& m) {
    put<std::uint64_t>(m.size());
    for (const auto& [k, v] : m) {
      put(k);
      put(v);
    }
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

class BinaryReader {
 public:
  explicit BinaryReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  template <class T>
  std::vector<T> get_vector() {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::uint64_t n = get<std::uint64_t>();
    if (n > left() / sizeof(T)) throw std::runtime_error("truncated (a list longer than the file)");
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
    return v;
  }
  std::string get_string() {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > left()) throw std::runtime_error("truncated (a string longer than the file)");
    const auto* p = reinterpret_cast<const char*>(take(n));
    return std::string(p, p + n);
  }
  template <class K, class V>
  std::map<K, V> get_map() {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > left() / (sizeof(K) + sizeof(V))) throw std::runtime_error("truncated (a map longer than the file)");
    std::map<K, V> m;
    for (std::uint64_t i = 0; i < n; ++i) {
      const K k = get<K>();
      m[k] = get<V>();
    }
    return m;
  }
  size_t left() const { return bytes_.size() - at_; }

 private:
  const std::uint8_t* take(size_t n) {
    if (n > left()) throw std::runtime_error("truncated");
    const std::uint8_t* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  std::span<const std::uint8_t> bytes_;
  size_t at_ = 0;
};

}  // namespace meniscus
