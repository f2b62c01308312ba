#include "wavanim/bake/folder_walk.h"

#include <algorithm>
#include <set>
#include <utility>

#include <sys/stat.h>

#include "wavanim/base/atomic_file.h"

namespace wavanim {

namespace fs = std::filesystem;

std::vector<fs::path> FilesUnder(const fs::path& folder, const std::function<bool(const fs::path&)>& accept) {
  std::vector<fs::path> found;
  std::set<std::pair<dev_t, ino_t>> visited;  // folders by identity, so a link loop ends
  std::vector<fs::path> pending{folder};
  while (!pending.empty()) {
    const fs::path dir = pending.back();
    pending.pop_back();
    struct stat st {};
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || !visited.insert({st.st_dev, st.st_ino}).second) continue;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const fs::path& p = it->path();
      if (IsOutputTemporary(p.filename().string())) continue;
      std::error_code status_ec;
      const fs::file_status status = fs::status(p, status_ec);  // follows links; a dangling or looping link fails
      if (status_ec) continue;
      if (fs::is_directory(status)) pending.push_back(p);
      else if (fs::is_regular_file(status) && accept(p)) found.push_back(p);
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

bool IsClipFileName(const fs::path& path) {
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* ext : {".bvh", ".amc", ".gltf", ".glb", ".acl.sjson", ".fbx", ".dae"})
    if (name.size() > std::char_traits<char>::length(ext) && name.ends_with(ext)) return true;
  return false;
}

std::string LowerExtension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace wavanim
