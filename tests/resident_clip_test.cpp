// The resident form (docs/format.md#resident): lossless against the packed
// form, sampled like it, its level of detail, and its validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include "codec_support.h"
#include "wavanim/bake/codec/wavelet_clip_writer.h"
#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/packed_clip_builder.h"
#include "wavanim/runtime/resident_clip_builder.h"
#include "wavanim/runtime/sampling_job.h"

namespace wavanim {
namespace {

using testing::LoadBaked;

using testing::Walk;

std::string PackedBake(const ImportedClip& walk, double tolerance_cm = 0.01) {
  BakeSettings s;
  s.fixed_tolerance_cm = tolerance_cm;
  s.levels = 0;
  s.coding = ClipCoding::kPacked;
  return BakeWaveletClip(walk.clip, s).bytes;
}

std::vector<std::int32_t> Quantised(const WaveletClip& clip, int a) {
  std::vector<std::int32_t> q(static_cast<std::size_t>(clip.frame_count()));
  clip.ReadQuantised(a, q.data());
  return q;
}

// The packed clip `wc` (0 levels) with animated signal a's samples replaced by q[a].
std::string PackedWithSamples(const WaveletClip& wc, const std::vector<std::vector<std::int32_t>>& q) {
  std::vector<wclip::AnimatedEntry> animated(wc.animated().begin(), wc.animated().end());
  for (std::size_t a = 0; a < animated.size(); ++a) {  // widths for the new samples (0 levels: unsigned from the bias)
    const auto [lo, hi] = std::minmax_element(q[a].begin(), q[a].end());
    animated[a].approximation_bias = *lo;
    int w = 0;
    while ((std::int64_t{1} << w) <= std::int64_t{*hi} - *lo) ++w;
    animated[a].width[0] = static_cast<std::uint8_t>(w);
  }
  return testing::PackedClipWith(wc, animated, q);
}

// The resident form of a loaded packed clip, loaded.
WaveletClipFile ResidentOf(const WaveletClip& packed) {
  std::string resident;
  EXPECT_EQ(BuildResidentClip(packed, &resident), "");
  return LoadBaked(resident);
}

// Max over joints and times of the rotation and translation differences of two clips' poses.
double MaxPoseDifference(const WaveletClip& a, int lod_a, const WaveletClip& b, int lod_b, const Skeleton& skeleton) {
  SamplingContext ca(a), cb(b);
  std::vector<Transform> pa(skeleton.joint_count()), pb(skeleton.joint_count());
  SamplingJob ja, jb;
  ja.clip = &a, ja.skeleton = &skeleton, ja.context = &ca, ja.output = pa, ja.level_of_detail = lod_a;
  jb.clip = &b, jb.skeleton = &skeleton, jb.context = &cb, jb.output = pb, jb.level_of_detail = lod_b;
  double worst = 0;
  const int n = a.frame_count();
  for (int k = 0; k < 4 * n + 50; ++k) {
    // Forward in quarter frames, then seeks.
    const double u = k < 4 * n ? k / 4.0 : std::fmod(k * 7.31, static_cast<double>(n));
    ja.time = jb.time = static_cast<float>(u / a.sample_rate());
    EXPECT_TRUE(ja.Run());
    EXPECT_TRUE(jb.Run());
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      worst = std::max<double>(worst, 1.0 - std::abs(glm::dot(pa[j].rotation, pb[j].rotation)));
      worst = std::max<double>(worst, glm::length(pa[j].translation - pb[j].translation));
    }
  }
  return worst;
}

TEST(ResidentClip, HoldsThePackedIntegersAtEveryFrameCount) {
  for (const int n : {1, 2, 3, 8, 9, 10, 16, 17, 63, 64, 65, 121}) {
    const ImportedClip walk = Walk(n);
    WaveletClipFile packed = LoadBaked(PackedBake(walk));
    std::string resident;
    ASSERT_EQ(BuildResidentClip(packed.clip(), &resident), "") << n;
    WaveletClipFile file = LoadBaked(resident);
    ASSERT_TRUE(file.clip().resident());
    ASSERT_EQ(file.clip().animated_count(), packed.clip().animated_count());
    for (int a = 0; a < static_cast<int>(packed.clip().animated_count()); ++a) {
      EXPECT_EQ(Quantised(file.clip(), a), Quantised(packed.clip(), a)) << n << " frames, signal " << a;
      ASSERT_EQ(static_cast<float>(file.clip().CoefficientStep(a, 0)), static_cast<float>(packed.clip().CoefficientStep(a, 0)));
    }
    if (n >= 64) {
      EXPECT_LT(resident.size(), packed.clip().size_bytes()) << n;
      int predicted = 0;  // a walk's signals move together: some residuals are predicted
      for (std::size_t a = 0; a < file.clip().animated_count(); ++a) predicted += file.clip().resident_signals()[a].reference != 0;
      EXPECT_GT(predicted, 0) << n;
    }
    // The same clip gives the same bytes.
    std::string again;
    ASSERT_EQ(BuildResidentClip(packed.clip(), &again), "");
    EXPECT_EQ(again, resident);
  }
}

TEST(ResidentClip, SamplesAsThePackedFormDoes) {
  const ImportedClip walk = Walk(203);
  WaveletClipFile packed = LoadBaked(PackedBake(walk));
  WaveletClipFile file = ResidentOf(packed.clip());
  EXPECT_LT(MaxPoseDifference(file.clip(), 0, packed.clip(), 0, *walk.clip.skeleton), 2e-6);
}

TEST(ResidentClip, ItsKeysAloneAreTheCoarseLevelOfDetail) {
  const ImportedClip walk = Walk(203);
  WaveletClipFile packed = LoadBaked(PackedBake(walk));
  WaveletClipFile file = ResidentOf(packed.clip());
  ASSERT_EQ(file.clip().detail_levels(), 1);
  // The reference: every residual zeroed, i.e. each frame the rounded linear
  // prediction from the keys around it.
  const int n = packed.clip().frame_count(), K = wclip::kResidentBlockFrames;
  std::vector<std::vector<std::int32_t>> keys_only;
  for (int a = 0; a < static_cast<int>(packed.clip().animated_count()); ++a) {
    std::vector<std::int32_t> q = Quantised(packed.clip(), a), p = q;
    for (int t = 0; t < n; ++t) {
      const int k0 = t / K * K, k1 = std::min(k0 + K, n - 1);
      if (t == k0 || k1 == k0) continue;
      p[t] = static_cast<std::int32_t>(q[k0] + wclip::ResidentPrediction(std::int64_t{q[k1]} - q[k0], t - k0, k1 - k0));
    }
    keys_only.push_back(p);
  }
  WaveletClipFile reference = LoadBaked(PackedWithSamples(packed.clip(), keys_only));
  const Skeleton& skeleton = *walk.clip.skeleton;
  EXPECT_LT(MaxPoseDifference(file.clip(), 1, reference.clip(), 0, skeleton), 2e-6);
  EXPECT_LT(MaxPoseDifference(file.clip(), 5, reference.clip(), 0, skeleton), 2e-6);  // clamped to the coarsest
  EXPECT_GT(MaxPoseDifference(file.clip(), 0, reference.clip(), 0, skeleton), 1e-5);  // the residuals matter
}

// A packed clip with levels: dropping l levels samples as the same clip with
// its l finest detail segments zeroed.
TEST(LevelOfDetail, DroppingWaveletLevelsZeroesTheFinestDetails) {
  const ImportedClip walk = Walk(150);
  BakeSettings s;
  s.fixed_tolerance_cm = 0.0002;  // fine: the detail coefficients are not all 0
  s.levels = 3;
  s.coding = ClipCoding::kPacked;
  WaveletClipFile packed = LoadBaked(BakeWaveletClip(walk.clip, s).bytes);
  const WaveletClip& clip = packed.clip();
  ASSERT_EQ(clip.detail_levels(), 3);
  for (int lod = 1; lod <= 3; ++lod) {
    std::vector<std::vector<std::int32_t>> zeroed;
    for (int a = 0; a < static_cast<int>(clip.animated_count()); ++a) {
      std::vector<std::int32_t> q = Quantised(clip, a);
      for (int i = clip.SegmentBegin(clip.levels() + 1 - lod); i < clip.frame_count(); ++i) q[i] = 0;
      zeroed.push_back(q);
    }
    WaveletClipFile reference = LoadBaked(testing::PackedClipWith(clip, clip.animated(), zeroed));  // same tables and widths
    const double same = MaxPoseDifference(clip, lod, reference.clip(), 0, *walk.clip.skeleton);
    const double dropped = MaxPoseDifference(clip, 0, reference.clip(), 0, *walk.clip.skeleton);
    EXPECT_LT(same, 3e-7) << lod;
    EXPECT_GT(dropped, 10 * same) << lod;  // the dropped details matter
  }
}

TEST(ResidentClip, NamesTheFieldOfACorruptPayloadBehindAValidChecksum) {
  const ImportedClip walk = Walk(60);
  BakeSettings s;
  s.fixed_tolerance_cm = 0.01;
  const std::string bytes = BakeWaveletClip(walk.clip, s).bytes;  // the default: resident
  WaveletClipFile good = LoadBaked(bytes);
  ASSERT_TRUE(good.clip().resident());
  const wclip::ResidentLayout l = good.clip().resident_layout();
  const std::size_t payload = good.clip().header().payload_offset;
  auto error = [&](std::size_t offset, const void* value, std::size_t size) {
    std::string b = bytes;
    std::memcpy(b.data() + offset, value, size);
    const std::uint32_t crc = Crc32(b.data() + 16, b.size() - 16);
    std::memcpy(b.data() + 12, &crc, 4);
    WaveletClipFile file;
    return file.Assign({reinterpret_cast<const std::byte*>(b.data()), b.size()}, "x.wclip");
  };
  const std::uint32_t sixteen = 16, one = 1;
  const std::uint8_t wide = 25, all_codes = 0xFF;
  const float nan = std::nanf("");
  EXPECT_NE(error(payload, &sixteen, 4).find("block length 16"), std::string::npos);
  EXPECT_NE(error(payload + 4, &one, 4).find("key rows"), std::string::npos);
  EXPECT_NE(error(payload + l.signal_offset, &nan, 4).find("scale"), std::string::npos);
  EXPECT_NE(error(payload + l.signal_offset + 12, &wide, 1).find("key width"), std::string::npos);
  EXPECT_NE(error(payload + l.signal_offset + 13, &wide, 1).find("width base"), std::string::npos);
  EXPECT_NE(error(payload + l.block_table_offset + 4, &one, 4).find("block 0 ends at 1"), std::string::npos);
  const std::uint32_t first_block = *reinterpret_cast<const std::uint32_t*>(good.clip().payload() + l.block_table_offset);
  EXPECT_NE(error(payload + first_block, &all_codes, 1).find("width codes say"), std::string::npos);
  EXPECT_NE(error(payload + good.clip().header().payload_size - 1, &one, 1).find("padding"), std::string::npos);
  const std::uint8_t levels = 1;
  EXPECT_NE(error(46, &levels, 1).find("no wavelet levels"), std::string::npos);
}


// A 16-byte aligned buffer of `size` zero bytes.
struct AlignedBuffer {
  struct alignas(16) Block { std::byte bytes[16]; };
  explicit AlignedBuffer(std::size_t bytes) : blocks((bytes + 15) / 16), size(bytes) {}
  std::byte* data() { return reinterpret_cast<std::byte*>(blocks.data()); }
  std::span<const std::byte> view() { return {data(), size}; }
  std::vector<Block> blocks;
  std::size_t size;
};

// What an engine does: the coarse part first (asking for more until it has
// enough), then LoadStreaming.
void LoadCoarse(const std::string& file, AlignedBuffer* buffer, WaveletClip* clip) {
  std::size_t have = 64;
  for (std::size_t want; (want = WaveletClip::StreamingCoarseBytes({reinterpret_cast<const std::byte*>(file.data()), have})) > have;) have = want;
  ASSERT_GT(have, 64u);
  std::memcpy(buffer->data(), file.data(), have);
  ASSERT_EQ(WaveletClip::LoadStreaming(buffer->view(), clip), "");
}

// Poses at every half frame of `clip` (its own context).
std::vector<Transform> PosesAt(const WaveletClip& clip, const Skeleton& skeleton, int lod) {
  SamplingContext context(clip);
  std::vector<Transform> all, pose(skeleton.joint_count());
  SamplingJob job;
  job.clip = &clip, job.skeleton = &skeleton, job.context = &context, job.output = pose, job.level_of_detail = lod;
  for (int k = 0; k < 2 * clip.frame_count(); ++k) {
    job.time = static_cast<float>(k / (2.0 * clip.sample_rate()));
    EXPECT_TRUE(job.Run());
    all.insert(all.end(), pose.begin(), pose.end());
  }
  return all;
}

bool SameBits(const std::vector<Transform>& a, const std::vector<Transform>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Transform)) == 0;
}

TEST(ResidentStreaming, SamplesKeysFirstThenEachPartAsItArrivesInAnyOrder) {
  const ImportedClip walk = Walk(2400);
  BakeSettings s;
  s.fixed_tolerance_cm = 0.002;
  const std::string file = BakeWaveletClip(walk.clip, s).bytes;
  WaveletClipFile whole = LoadBaked(file);
  const Skeleton& skeleton = *walk.clip.skeleton;
  AlignedBuffer buffer(file.size());
  WaveletClip streamed;
  LoadCoarse(file, &buffer, &streamed);
  const int parts = streamed.streaming_part_count();
  ASSERT_GE(parts, 3);
  const std::vector<Transform> full = PosesAt(whole.clip(), skeleton, 0), coarse = PosesAt(whole.clip(), skeleton, 1);
  EXPECT_TRUE(SameBits(PosesAt(streamed, skeleton, 0), coarse));  // nothing but keys yet
  // Registering a part before its bytes are there, or with a byte corrupted, fails and changes nothing.
  EXPECT_NE(streamed.RegisterStreamingPart(0).find("checksum"), std::string::npos);
  EXPECT_NE(streamed.RegisterStreamingPart(parts), "");  // no such part
  EXPECT_EQ(streamed.StreamingPartRange(parts), (std::pair<std::size_t, std::size_t>{0, 0}));
  EXPECT_EQ(streamed.StreamingPartRange(-1), (std::pair<std::size_t, std::size_t>{0, 0}));
  std::vector<int> order(parts);
  for (int p = 0; p < parts; ++p) order[p] = p;
  std::shuffle(order.begin(), order.end(), std::mt19937(5));
  for (const int p : order) {
    const auto [begin, end] = streamed.StreamingPartRange(p);
    ASSERT_LT(begin, end);
    std::memcpy(buffer.data() + begin, file.data() + begin, end - begin);
    buffer.data()[begin + 3] ^= std::byte{0x10};
    EXPECT_NE(streamed.RegisterStreamingPart(p), "");
    buffer.data()[begin + 3] ^= std::byte{0x10};
    ASSERT_EQ(streamed.RegisterStreamingPart(p), "");
  }
  EXPECT_TRUE(SameBits(PosesAt(streamed, skeleton, 0), full));
}

// Characters sample on several threads while the parts arrive (the
// ThreadSanitizer build runs the same through wavanim-crowd --stream).
TEST(ResidentStreaming, ThreadsSampleWhilePartsArrive) {
  const ImportedClip walk = Walk(2400);
  BakeSettings s;
  s.fixed_tolerance_cm = 0.002;
  const std::string file = BakeWaveletClip(walk.clip, s).bytes;
  const Skeleton& skeleton = *walk.clip.skeleton;
  AlignedBuffer buffer(file.size());
  WaveletClip streamed;
  LoadCoarse(file, &buffer, &streamed);
  std::atomic<bool> done{false};
  std::vector<std::thread> threads;
  std::atomic<int> bad{0};
  for (int t = 0; t < 3; ++t)
    threads.emplace_back([&, t] {
      SamplingContext context(streamed);
      std::vector<Transform> pose(skeleton.joint_count());
      SamplingJob job;
      job.clip = &streamed, job.skeleton = &skeleton, job.context = &context, job.output = pose, job.loop = true;
      for (int k = 0; !done.load() || k < 2000; ++k) {
        job.time = t == 0 ? k / 60.0f : std::fmod(k * 0.377f, streamed.duration());  // one plays, two seek
        if (!job.Run() || !std::isfinite(pose[1].rotation.w)) ++bad;
      }
    });
  std::vector<int> order(streamed.streaming_part_count());
  for (std::size_t p = 0; p < order.size(); ++p) order[p] = static_cast<int>(p);
  std::shuffle(order.begin(), order.end(), std::mt19937(11));
  for (const int p : order) {
    const auto [begin, end] = streamed.StreamingPartRange(p);
    std::memcpy(buffer.data() + begin, file.data() + begin, end - begin);
    EXPECT_EQ(streamed.RegisterStreamingPart(p), "");
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  done = true;
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(bad.load(), 0);
  for (int b = 0; b < static_cast<int>(streamed.resident_layout().block_count); ++b) EXPECT_TRUE(streamed.BlockPresent(b));
}

// --effort fast: one coarsening pass, the target still met, far fewer evaluations.
TEST(BakeEffort, FastMeetsTheTargetWithAFractionOfTheEvaluations) {
  const ImportedClip walk = Walk(240);
  BakeSettings s;
  s.value = 0.02;
  const BakeResult full = BakeWaveletClip(walk.clip, s);
  s.effort = Effort::kFast;
  const BakeResult fast = BakeWaveletClip(walk.clip, s);
  ASSERT_TRUE(full.target_met);
  ASSERT_TRUE(fast.target_met);
  EXPECT_LE(fast.error.max_virtual_vertex_error_cm, 0.02);
  EXPECT_LT(2 * fast.evaluations, full.evaluations);
  EXPECT_LE(full.bytes.size(), fast.bytes.size());
}

}  // namespace
}  // namespace wavanim
