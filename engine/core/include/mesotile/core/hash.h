// A small, fast, non-cryptographic 64-bit hash (cache keys and file checksums of the atlas and
// tiling caches).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace mesotile {

class Hasher {
 public:
  explicit Hasher(std::uint64_t seed = 0x6d65736f74696c65ull) : state_(seed) {}
  Hasher& bytes(const void* data, std::size_t size);
  Hasher& text(std::string_view s) { return u64(s.size()).bytes(s.data(), s.size()); }
  Hasher& u64(std::uint64_t v) { return bytes(&v, sizeof v); }
  Hasher& f64(double v) { return bytes(&v, sizeof v); }
  std::uint64_t digest() const;

 private:
  std::uint64_t state_;
  std::uint64_t length_ = 0;
};

inline std::uint64_t hash_bytes(std::span<const std::uint8_t> data) {
  return Hasher().bytes(data.data(), data.size()).digest();
}

}  // namespace mesotile
