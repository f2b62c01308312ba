// ACL clip text format (.acl.sjson, version 1) reader, so clips can be
// compared with ACL on exactly the same data: bones with parents and bind
// transforms (rotation [x, y, z, w], translation, scale), per-sample
// rotation / translation / scale tracks, centimetres (converted to metres).
// A bone without a track, or a track without one of its parts, holds the bind
// value. The clip's error_threshold and per-bone vertex_distance are kept in
// SourceInfo for the metrics.
#pragma once

#include <string>
#include <string_view>

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

ImportedClip ImportAclSjson(std::string_view text, const std::string& file_name, const ImportOptions& options = {});
ImportedClip ImportAclSjsonFile(const std::string& path, const ImportOptions& options = {});

}  // namespace wavanim
