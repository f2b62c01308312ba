// FNV-1a 64: the identity hashes of wavanim's data (a skeleton's layout, a
// pose layout, a clip's content id). Not a checksum (that is CRC-32, crc32.h).
#pragma once

#include <cstddef>
#include <cstdint>

namespace wavanim {

inline constexpr std::uint64_t kFnv1aOffset = 1469598103934665603ull;

// Hashes `size` bytes on top of `h` (start from kFnv1aOffset; chain calls to hash a sequence).
inline std::uint64_t Fnv1a64(const void* data, std::size_t size, std::uint64_t h = kFnv1aOffset) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= bytes[i];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace wavanim
