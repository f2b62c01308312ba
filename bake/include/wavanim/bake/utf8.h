// Names in mocap files are bytes: old tools write Latin-1 or Shift-JIS, not
// always UTF-8. wavanim keeps them as read and accepts them everywhere; where
// a format requires UTF-8 (JSON reports, glTF), each byte that is not part of
// a valid UTF-8 sequence is written as the Latin-1 character of that byte
// (0xFC -> U+00FC "ü"), which is right for Latin-1 files and lossless to read.
#pragma once

#include <string>
#include <string_view>

namespace wavanim {

// `bytes` as valid UTF-8: valid sequences kept, other bytes as U+0080..U+00FF.
std::string ValidUtf8(std::string_view bytes);

}  // namespace wavanim
