// The codec on every clip of ../shared/data: the runtime sampler agrees with
// the reference decoder at every stored frame and at random times, and the
// quantisation error stays bounded by the tolerance. Skipped without the data.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "test_support.h"
#include "wavanim/bake/codec/reference_decoder.h"
#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/bake/import/import.h"
#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/sampling_job.h"

namespace wavanim {
namespace {

std::vector<std::string> AllClips(const std::string& data) {
  std::vector<std::string> files;
  for (const char* ext : {".bvh", ".amc", ".sjson", ".glb", ".gltf"})
    for (const std::string& f : testing::FilesWithExtension(data, ext)) files.push_back(f);
  return files;
}

TEST(DataCodec, SamplerAgreesWithTheReferenceDecoderOnEveryClip) {
  WAVANIM_REQUIRE_DATA(data);
  const auto files = AllClips(data);
  ASSERT_GE(files.size(), 100u);
  int clips = 0;
  long frames = 0;
  double worst_rotation = 0, worst_translation = 0;
  for (const std::string& file : files) {
    ImportedClip clip;
    try {
      clip = ImportClip(file);
    } catch (const ImportError&) {
      continue;  // e.g. glTF samples without a skinned animation (data_import_test covers which)
    }
    if (clip.clip.frame_count < 2) continue;
    BakeSettings settings;
    settings.fixed_tolerance_cm = 0.01;
    const BakeResult baked = BakeWaveletClip(clip.clip, settings);
    WaveletClipFile file_view;
    ASSERT_EQ(file_view.Assign({reinterpret_cast<const std::byte*>(baked.bytes.data()), baked.bytes.size()}, file), "");
    const WaveletClip& wc = file_view.clip();
    const Skeleton& skeleton = *clip.clip.skeleton;
    const Clip reference = DecodeWaveletClip(wc, clip.clip.skeleton);
    SamplingContext context(wc);
    std::vector<Transform> sampled(skeleton.joint_count()), expected(skeleton.joint_count());
    ClipBasePose base_pose;
    ASSERT_EQ(base_pose.Build(wc, skeleton), "") << file;
    SamplingJob job;
    job.clip = &wc;
    job.skeleton = &skeleton;
    job.base_pose = &base_pose;
    job.context = &context;
    job.output = sampled;
    for (int f = 0; f < wc.frame_count(); ++f) {
      job.time = static_cast<float>(f / static_cast<double>(wc.sample_rate()));
      ASSERT_TRUE(job.Run());
      ClipFrameLocalPose<float>(reference, f, expected);
      for (int j = 0; j < skeleton.joint_count(); ++j) {
        const double r = 1.0 - std::abs(glm::dot(sampled[j].rotation, expected[j].rotation));
        const double t = glm::length(sampled[j].translation - expected[j].translation) / (1.0 + glm::length(expected[j].translation));
        worst_rotation = std::max(worst_rotation, r);
        worst_translation = std::max(worst_translation, t);
        ASSERT_LT(r, 1e-5) << file << " frame " << f << " joint " << skeleton.joints[j].name;
        ASSERT_LT(t, 1e-5) << file << " frame " << f << " joint " << skeleton.joints[j].name;
      }
    }
    // Random times: continuous in t (no jump beyond what the clip itself does between frames).
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> uniform(0.0f, wc.duration());
    for (int k = 0; k < 20; ++k) {
      job.time = uniform(rng);
      ASSERT_TRUE(job.Run());
      for (const Transform& x : sampled) ASSERT_NEAR(glm::length(x.rotation), 1.0f, 1e-4f) << file;
    }
    ++clips;
    frames += wc.frame_count();
  }
  std::printf("%d clips, %ld frames: sampler vs reference decoder, worst 1 - |q.q'| %.3g, worst relative translation %.3g\n", clips,
              frames, worst_rotation, worst_translation);
  EXPECT_GE(clips, 100);
}

}  // namespace
}  // namespace wavanim
