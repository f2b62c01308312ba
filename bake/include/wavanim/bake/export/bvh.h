// BVH writer. A clip imported from BVH is written with its own hierarchy,
// joint names, channel order and unit, so the output compares line by line
// with the input. Other sources get one BVH joint per joint: 6 channels
// (Xposition Yposition Zposition + rotations) on roots and on joints with
// animated translation, 3 rotation channels in the joint's rotation order on
// joints that rotate, none on fixed joints; quaternion and ASF-axis rotations
// are converted to continuous Euler angles. Scale is not representable in BVH
// and is dropped (reported in `warnings`).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

struct BvhExportOptions {
  std::optional<double> unit_in_metres;  // default: the source's unit
};

std::string ExportBvh(const ImportedClip& clip, const BvhExportOptions& options = {},
                      std::vector<std::string>* warnings = nullptr);
void ExportBvhFile(const ImportedClip& clip, const std::string& path, const BvhExportOptions& options = {},
                   std::vector<std::string>* warnings = nullptr);

}  // namespace wavanim
