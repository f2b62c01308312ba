// A documented guess of a file's length unit from the size of its skeleton,
// for formats (BVH) that do not state one: people are 1.4-2.0 m tall.
#pragma once

#include <string>

#include "wavanim/runtime/skeleton.h"

namespace wavanim {

struct UnitGuess {
  double unit_in_metres = 1.0;
  std::string unit_name;
  std::string reason;
};

// `skeleton` has its rest translations still in file units. The rest-pose
// extent (largest side of the bounding box of joints and end sites) is tried
// in cm, the ASF unit (CMU), m, inches and mm, in that order; the first that
// makes it 1.4-2.0 m wins, else the one closest to 1.7 m.
UnitGuess GuessUnitFromRestPose(const Skeleton& skeleton);

// Rest-pose bounding-box largest side, in the skeleton's units.
double RestPoseExtent(const Skeleton& skeleton);

}  // namespace wavanim
