#include "wavanim/bake/default_assets.h"

#include <cstdlib>
#include <system_error>

#include "wavanim/base/error.h"

namespace wavanim {

std::filesystem::path ExecutableFolder() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : exe.parent_path();
}

std::filesystem::path DefaultPriorUnder(const std::filesystem::path& prefix) { return prefix / "share" / "wavanim" / "default.wprior"; }

namespace {

// The search both defaults share: $`variable` when set (an error when `found`
// rejects it: a path the user named), else `relative` under the executable's
// folder's parent (bin/../share in an install), else under the build tree the
// tool was built in, else nothing.
std::optional<std::filesystem::path> FindAsset(const char* variable, const std::filesystem::path& relative,
                                               bool (*found)(const std::filesystem::path&), const char* what) {
  if (const char* named = std::getenv(variable); named && *named) {
    if (!found(named)) throw Error(std::string(variable) + " names " + named + ", " + what);
    return std::filesystem::path(named);
  }
  if (const std::filesystem::path folder = ExecutableFolder(); !folder.empty())
    if (const std::filesystem::path beside = folder.parent_path() / relative; found(beside)) return beside;
#ifdef WAVANIM_BUILD_TREE
  // A tool run from the build tree (bake/, examples/drag/, ...): what the scripts wrote there.
  if (const std::filesystem::path built = std::filesystem::path(WAVANIM_BUILD_TREE) / relative; found(built)) return built;
#endif
  return std::nullopt;
}

bool IsFile(const std::filesystem::path& p) {
  std::error_code error;
  return std::filesystem::is_regular_file(p, error);
}

bool IsViewerPage(const std::filesystem::path& p) { return IsFile(p / "index.html"); }

}  // namespace

std::optional<std::filesystem::path> DefaultPriorPath() {
  return FindAsset("WAVANIM_PRIOR", DefaultPriorUnder(""), IsFile, "which is not a file");
}

std::optional<std::filesystem::path> ViewerPagePath() {
  return FindAsset("WAVANIM_WEB", std::filesystem::path("share") / "wavanim" / "web", IsViewerPage, "which holds no index.html");
}

}  // namespace wavanim
