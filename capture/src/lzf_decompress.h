// LZF decompression (the codec of PCD's binary_compressed data): literal runs
// and back-references, each checked against both buffers.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace wavanim::capture {

// Decompresses `in` into exactly `out_size` bytes; an empty string on success,
// otherwise what is wrong (a reference before the start, output overrun or
// short).
std::string LzfDecompress(std::string_view in, std::size_t out_size, std::string* out);

}  // namespace wavanim::capture
