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

std::optional<std::filesystem::path> DefaultPriorPath() {
  if (const char* named = std::getenv("WAVANIM_PRIOR"); named && *named) {
    if (!std::filesystem::is_regular_file(named)) throw Error(std::string("WAVANIM_PRIOR names ") + named + ", which is not a file");
    return std::filesystem::path(named);
  }
  std::error_code error;
  if (const std::filesystem::path folder = ExecutableFolder(); !folder.empty())
    if (const std::filesystem::path beside = DefaultPriorUnder(folder.parent_path()); std::filesystem::is_regular_file(beside, error)) return beside;
#ifdef WAVANIM_BUILD_TREE
  // A tool run from the build tree (bake/, examples/drag/, ...): the prior
  // scripts/train_default_prior.sh wrote there.
  if (const std::filesystem::path built = DefaultPriorUnder(WAVANIM_BUILD_TREE); std::filesystem::is_regular_file(built, error)) return built;
#endif
  return std::nullopt;
}

std::optional<std::filesystem::path> ViewerPagePath() {
  std::error_code error;
  auto page = [&](const std::filesystem::path& folder) { return std::filesystem::is_regular_file(folder / "index.html", error); };
  if (const char* named = std::getenv("WAVANIM_WEB"); named && *named) {
    if (!page(named)) throw Error(std::string("WAVANIM_WEB names ") + named + ", which holds no index.html");
    return std::filesystem::path(named);
  }
  if (const std::filesystem::path folder = ExecutableFolder(); !folder.empty())
    if (const std::filesystem::path beside = folder.parent_path() / "share" / "wavanim" / "web"; page(beside)) return beside;
#ifdef WAVANIM_BUILD_TREE
  if (const std::filesystem::path built = std::filesystem::path(WAVANIM_BUILD_TREE) / "share" / "wavanim" / "web"; page(built)) return built;
#endif
  return std::nullopt;
}

}  // namespace wavanim
