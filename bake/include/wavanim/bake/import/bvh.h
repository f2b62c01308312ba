// BVH (Biovision hierarchy) reader. Any hierarchy, any channel order per joint,
// 3- and 6-channel joints (translation on any joint), End Sites, CRLF, tabs.
// Position channels replace the joint's OFFSET component-wise (Blender's
// reading). The unit is taken from ImportOptions::unit_in_metres, else
// guessed from the rest-pose height (docs/formats.md#bvh).
#pragma once

#include <string>
#include <string_view>

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

// Deepest joint nesting the reader accepts, and the writer writes.
inline constexpr int kBvhMaxDepth = 256;

ImportedClip ImportBvh(std::string_view text, const std::string& file_name, const ImportOptions& options = {});
ImportedClip ImportBvhFile(const std::string& path, const ImportOptions& options = {});

}  // namespace wavanim
