// The C++ runtime's answer for Consumer.cs: a clip sampled at 20 times, every
// joint's model-space position ("time joint x y z").
#include <cstdio>
#include <vector>

#include "wavanim/runtime/local_to_model.h"
#include "wavanim/runtime/sampling_job.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  wavanim::WaveletClipFile file;
  wavanim::Skeleton skeleton;
  if (std::string e = file.Open(argv[1]); !e.empty() || !wavanim::ReadEmbeddedSkeleton(file.clip(), &skeleton).empty()) return 1;
  wavanim::SamplingContext context(file.clip());
  std::vector<wavanim::Transform> pose(static_cast<std::size_t>(skeleton.joint_count()));
  std::vector<glm::mat4> model(pose.size());
  for (int i = 0; i < 20; ++i) {
    wavanim::SamplingJob job;
    job.clip = &file.clip();
    job.skeleton = &skeleton;
    job.time = file.clip().duration() * static_cast<float>(i) / 19.0f;
    job.loop = true;
    job.context = &context;
    job.output = pose;
    if (!job.Run()) return 1;
    wavanim::LocalToModel<float>(skeleton, pose, model);
    for (std::size_t j = 0; j < model.size(); ++j)
      std::printf("%d %zu %.9g %.9g %.9g\n", i, j, model[j][3][0], model[j][3][1], model[j][3][2]);
  }
  return 0;
}
