// A baked wavelet clip as an ImportedClip: decoded by the reference decoder
// (foot corrections applied), with the skeleton embedded in the asset, or —
// for assets baked with --strip-skeleton — the skeleton of another file of
// the same layout (ImportOptions::wclip_skeleton_path).
#pragma once

#include <string>

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

ImportedClip ImportWclipFile(const std::string& path, const ImportOptions& options = {});

}  // namespace wavanim
