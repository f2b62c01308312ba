// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, initial value and final
// xor 0xFFFFFFFF): the checksum of wavanim's binary assets. Check value:
// Crc32("123456789") == 0xCBF43926.
#pragma once

#include <cstddef>
#include <cstdint>

namespace wavanim {

std::uint32_t Crc32(const void* data, std::size_t size, std::uint32_t previous = 0);

}  // namespace wavanim
