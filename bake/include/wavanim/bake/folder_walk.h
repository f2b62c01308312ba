// The clip files under a folder, as every command that takes folders finds
// them: links to folders followed but each folder visited once (a link loop
// is skipped), entries that cannot be read skipped, the tool's own
// temporaries skipped, the result sorted so that runs are reproducible.
#pragma once

#include <filesystem>
#include <string>
#include <functional>
#include <vector>

namespace wavanim {

std::vector<std::filesystem::path> FilesUnder(const std::filesystem::path& folder,
                                              const std::function<bool(const std::filesystem::path&)>& accept);

// .bvh, .amc, .gltf, .glb, .acl.sjson, .fbx, .dae (any letter case).
bool IsClipFileName(const std::filesystem::path& path);

// The extension of `path` in lower case, with its dot (".ply"), or empty.
std::string LowerExtension(const std::filesystem::path& path);

}  // namespace wavanim
