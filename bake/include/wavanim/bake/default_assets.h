// Where the tools find the assets they use when none is named: the default
// pose prior that `wavanim pose`, `wavanim-drag` and the viewer load without
// --prior (docs/poser.md#default-prior).
#pragma once

#include <filesystem>
#include <optional>

namespace wavanim {

// The folder of the running executable (Linux: /proc/self/exe); empty when
// it cannot be read.
std::filesystem::path ExecutableFolder();

// The default prior: $WAVANIM_PRIOR when set (an error when that file does
// not exist: a path the user named), else share/wavanim/default.wprior
// beside the executable's folder (bin/../share in an install), else the one
// in the build tree the tool was built in (build/release/share/wavanim),
// else nothing.
std::optional<std::filesystem::path> DefaultPriorPath();

// Where scripts/train_default_prior.sh writes it in a build tree, and the
// install puts it: share/wavanim/default.wprior under `prefix`.
std::filesystem::path DefaultPriorUnder(const std::filesystem::path& prefix);

// The browser viewer's built page (scripts/build_web.sh writes it into
// share/wavanim/web of a build tree; the install puts it beside the prior):
// $WAVANIM_WEB when set, else the same search as DefaultPriorPath; nothing
// when no folder with an index.html is found.
std::optional<std::filesystem::path> ViewerPagePath();

}  // namespace wavanim
