// A procedural walk on a CMU-like 31-joint skeleton (the joint names and
// hierarchy of the CMU Motionbuilder-friendly BVH, ZYX Euler channels, 6-channel
// root), so that tests and the demo need no data files. Deterministic.
#pragma once

#include "wavanim/bake/imported_clip.h"

namespace wavanim {

struct SyntheticWalkOptions {
  int frames = 240;
  double sample_rate = 120.0;
  double speed = 1.2;                  // m/s forward (+Z)
  double stride_frequency = 0.9;       // gait cycles per second
  double turn_degrees_per_second = 20; // steady yaw, so long clips pass +-180 degrees
};

ImportedClip MakeSyntheticWalk(const SyntheticWalkOptions& options = {});

}  // namespace wavanim
