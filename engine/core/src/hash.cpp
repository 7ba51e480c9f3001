#include <mesotile/core/hash.h>

#include <cstring>

namespace mesotile {
namespace {
// The 64-bit finalizer of MurmurHash3 / splitmix64: every input bit affects every output bit.
std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  x ^= x >> 31;
  return x;
}
constexpr std::uint64_t kMultiplier = 0x9e3779b97f4a7c15ull;
}  // namespace

Hasher& Hasher::bytes(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::size_t i = 0;
  // Eight bytes at a time (little-endian words on this project's platforms), then the tail.
  for (; i + 8 <= size; i += 8) {
    std::uint64_t word;
    std::memcpy(&word, p + i, 8);
    state_ = (state_ ^ mix(word + length_ + i)) * kMultiplier;
  }
  if (i < size) {
    std::uint64_t word = 0;
    std::memcpy(&word, p + i, size - i);
    state_ = (state_ ^ mix(word ^ (std::uint64_t(size - i) << 56) ^ (length_ + i))) * kMultiplier;
  }
  length_ += size;
  return *this;
}

std::uint64_t Hasher::digest() const { return mix(state_ ^ mix(length_)); }

}  // namespace mesotile
