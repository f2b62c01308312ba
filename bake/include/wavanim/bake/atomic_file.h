// Writes a whole output file or nothing: the bytes go to a temporary file in
// the destination folder, which is renamed over the destination only once
// completely written and flushed. A failed command leaves nothing behind.
#pragma once

#include <string>
#include <string_view>

namespace wavanim {

// Throws wavanim::Error naming the path on any failure.
void WriteFileAtomically(const std::string& path, std::string_view bytes);

}  // namespace wavanim
