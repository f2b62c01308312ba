// The poser's request as JSON (docs/poser.md#constraint-files): the camera,
// the weights and the constraints, joints by name. `wavanim pose` reads it
// from a file, the browser viewer (web/wasm) from the page.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wavanim/ik/poser.h"

namespace wavanim {

// Fills options.camera and options.weights from the request (the rest of
// `options` is left as it is) and appends its constraints; a fixed constraint
// without a target, or a depth constraint without a depth, holds the point
// where it is in the pose `current` (channel values of `skeleton`). Throws
// ImportError(name, "constraints[2].joint", what) at the first problem.
void ReadPoseRequest(std::string_view json, const std::string& name, const Skeleton& skeleton, std::span<const float> current,
                     PoserOptions& options, std::vector<Constraint>& constraints);

}  // namespace wavanim
