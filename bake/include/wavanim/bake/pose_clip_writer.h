// Poses into a clip of their skeleton (tracked by capture/, synthesized by
// synthesis/): each frame's local transforms written into the skeleton's channels (Euler channels as the
// angles nearest the previous frame's, through the ASF axis frame;
// quaternion channels with the sign of the previous frame), so the motion
// can be exported, baked and compared like any imported clip.
#pragma once

#include <span>
#include <vector>

#include "wavanim/runtime/clip.h"
#include "wavanim/runtime/transform.h"

namespace wavanim {

class PoseClipWriter {
 public:
  // `clip` must have its skeleton and be allocated for the frames to write.
  explicit PoseClipWriter(Clip* clip);
  void Store(int frame, std::span<const TransformT<double>> local);

 private:
  Clip* clip_;
  std::vector<glm::dvec3> previous_euler_;
  std::vector<glm::dquat> previous_quaternion_;
};

}  // namespace wavanim
