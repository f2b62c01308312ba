#include <gtest/gtest.h>

#include "codec_support.h"

#include "wavanim/runtime/local_pose.h"
#include "wavanim/runtime/packed_clip_builder.h"

namespace wavanim::testing {

std::string PackedClipWith(const WaveletClip& wc, std::span<const wclip::AnimatedEntry> animated, const std::vector<std::vector<std::int32_t>>& q) {
  wclip::PackedClipTables t;
  t.skeleton_hash = wc.skeleton_hash();
  t.frame_count = static_cast<std::uint32_t>(wc.frame_count());
  t.sample_rate = wc.sample_rate();
  t.levels = wc.levels();
  for (int s = 0; s < wclip::kMaxSegments; ++s) t.segment_gain[s] = wc.header().segment_gain[s];
  t.joints.assign(wc.joints().begin(), wc.joints().end());
  t.signals.assign(wc.signals().begin(), wc.signals().end());
  t.constants.assign(wc.constants().begin(), wc.constants().end());
  t.animated.assign(animated.begin(), animated.end());
  t.feet.assign(wc.feet().begin(), wc.feet().end());
  t.skeleton_section = wc.skeleton_section();
  wclip::PackedClipLayout layout;
  EXPECT_EQ(wclip::LayOutPackedClip(t, &layout), "");
  std::string bytes(layout.header.total_size, '\0');
  auto* file = reinterpret_cast<std::uint8_t*>(bytes.data());
  wclip::WritePackedClipTables(t, layout, file);
  for (std::size_t a = 0; a < t.animated.size(); ++a)
    EXPECT_TRUE(wclip::WriteSignalLanes(layout.planes, t.animated, static_cast<int>(a), layout.segment_begin, q[a].data(), layout.payload(file))) << a;
  wclip::SealPackedClip(file);
  return bytes;
}

ImportedClip QuaternionWalk(int frames) {
  SyntheticWalkOptions options;
  options.frames = frames;
  const ImportedClip walk = MakeSyntheticWalk(options);
  const Skeleton& from = *walk.clip.skeleton;
  auto to = std::make_shared<Skeleton>();
  to->joints = from.joints;
  to->end_sites = from.end_sites;
  for (int j = 0; j < from.joint_count(); ++j) {
    const JointChannelIndices& idx = from.joint_channels(j);
    for (int a = 0; a < 3; ++a)
      if (idx[a] >= 0) to->channels.push_back({j, static_cast<ChannelType>(a), false, 0, 0});
    if (from.HasEulerRotation(j)) {
      for (int c = 0; c < 4; ++c) to->channels.push_back({j, static_cast<ChannelType>(static_cast<int>(ChannelType::kQuaternionX) + c), false, 0, 0});
    }
  }
  EXPECT_EQ(to->Finalize(), "");
  ImportedClip out;
  out.clip.skeleton = to;
  out.clip.sample_rate = walk.clip.sample_rate;
  out.clip.Allocate(frames);
  std::vector<Transform> local(from.joint_count());
  for (int f = 0; f < frames; ++f) {
    ClipFrameLocalPose<float>(walk.clip, f, local);
    for (int c = 0; c < to->channel_count(); ++c) {
      const Channel& ch = to->channels[c];
      const Transform& x = local[ch.joint];
      float v = 0;
      switch (ch.type) {
        case ChannelType::kQuaternionX: v = x.rotation.x; break;
        case ChannelType::kQuaternionY: v = x.rotation.y; break;
        case ChannelType::kQuaternionZ: v = x.rotation.z; break;
        case ChannelType::kQuaternionW: v = x.rotation.w; break;
        default: v = x.translation[ChannelComponent(ch.type)]; break;
      }
      // Flip the sign every 7 frames: a quaternion track may change hemisphere at will.
      if (IsQuaternion(ch.type) && (f / 7) % 2 == 1) v = -v;
      out.clip.channel(c)[f] = v;
    }
  }
  return out;
}

}  // namespace wavanim::testing
