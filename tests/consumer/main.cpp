// Builds a two-joint skeleton, poses it with one Euler channel and prints the
// child's model-space position: exits 0 only if FK gives the expected point.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <wavanim/runtime/clip.h>
#include <wavanim/runtime/local_pose.h>
#include <wavanim/runtime/local_to_model.h>

int main() {
  auto skeleton = std::make_shared<wavanim::Skeleton>();
  skeleton->joints.resize(2);
  skeleton->joints[0].name = "root";
  skeleton->joints[1].name = "tip";
  skeleton->joints[1].parent = 0;
  skeleton->joints[1].rest.translation = {1.0f, 0.0f, 0.0f};
  skeleton->channels.push_back({0, wavanim::ChannelType::kEulerZ});
  if (!skeleton->Finalize().empty()) return 1;
  wavanim::Clip clip;
  clip.skeleton = skeleton;
  clip.Allocate(1);
  clip.channel(0)[0] = 1.5707963f;  // 90 degrees about z
  std::vector<wavanim::Transform> local(2);
  std::vector<glm::mat4> model(2);
  wavanim::ClipFrameLocalPose<float>(clip, 0, local);
  wavanim::LocalToModel<float>(*skeleton, local, model);
  const glm::vec3 tip = wavanim::Position(model[1]);
  std::printf("tip at (%.3f, %.3f, %.3f)\n", tip.x, tip.y, tip.z);
  return std::abs(tip.x) < 1e-5f && std::abs(tip.y - 1.0f) < 1e-5f ? 0 : 1;
}
