// The packed payload's coefficient planes (docs/format.md#planes): the exact
// byte layout of a small case, round trips, and the checks Load relies on.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "wavanim/runtime/coefficient_planes.h"

namespace wavanim::wclip {
namespace {

// n = 5 frames, 1 level: segment 0 (approximation) has 3 coefficients, segment 1 has 2.
constexpr int kBegin[] = {0, 3, 5};
const float kGain[kMaxSegments] = {1.0f, 0.5f, 1, 1, 1, 1, 1, 1};

std::vector<AnimatedEntry> Entries() {
  std::vector<AnimatedEntry> e(3);
  e[0].step = 0.25f, e[0].approximation_bias = -3, e[0].width[0] = 3, e[0].width[1] = 10;  // int8, int16
  e[1].step = 2.0f, e[1].approximation_bias = 100, e[1].width[0] = 20, e[1].width[1] = 0;  // int32, nothing
  e[2].step = 1.0f, e[2].approximation_bias = 7, e[2].width[0] = 0, e[2].width[1] = 8;     // nothing (all 7), int8
  return e;
}

// q of each signal: approximation then details, fitting the widths above.
const std::int32_t kQ[3][5] = {{-3, 4, 1, -512, 511}, {100, 100 + (1 << 20) - 1, 5000, 0, 0}, {7, 7, 7, -128, 127}};

template <typename T>
T At(const std::vector<std::uint8_t>& payload, std::size_t offset) {
  T v;
  std::memcpy(&v, payload.data() + offset, sizeof v);
  return v;
}

std::vector<std::uint8_t> Write(const PlaneLayout& layout, const std::vector<AnimatedEntry>& e) {
  std::vector<std::uint8_t> payload(layout.payload_size, 0);
  WriteLaneTables(layout, e, kGain, payload.data());
  for (int a = 0; a < 3; ++a) EXPECT_TRUE(WriteSignalLanes(layout, e, a, kBegin, kQ[a], payload.data()));
  return payload;
}

TEST(CoefficientPlanes, ExactLayoutOfASmallCase) {
  const std::vector<AnimatedEntry> e = Entries();
  const PlaneLayout layout = ComputePlaneLayout(e, 1, kBegin, 1);
  // One lane size per signal, from its widest segment: a1 4 B (20 bits),
  // a0 2 B (10), a2 1 B (8). Lanes (and value positions): a1, a0, a2, in every segment.
  EXPECT_EQ(layout.lane_count, 3u);
  EXPECT_EQ(layout.max_plane_lanes, 1u);
  EXPECT_EQ(layout.position_offset, 16u);    // 3 x u16 lane table, padded to 16
  EXPECT_EQ(layout.lane_scale_offset, 32u);  // 3 x u16 positions, padded
  EXPECT_EQ(layout.base_offset, 48u);        // 3 x f32 scales, padded
  EXPECT_EQ(layout.plane[0][0].offset, 64u);  // 3 bases (12 bytes), padded
  EXPECT_EQ(layout.plane[0][1].offset, 80u);  // after 3 rows x 4 bytes
  EXPECT_EQ(layout.plane[0][2].offset, 96u);  // after 3 rows x 2 bytes, aligned
  EXPECT_EQ(layout.plane[1][0].offset, 112u);
  EXPECT_EQ(layout.plane[1][1].offset, 128u);
  EXPECT_EQ(layout.plane[1][2].offset, 144u);
  for (int s = 0; s < 2; ++s)
    for (int c = 0; c < kLaneSizeCount; ++c) {
      EXPECT_EQ(layout.plane[s][c].lanes, 1u) << s << " " << c;
      EXPECT_EQ(layout.plane[s][c].first_lane, static_cast<std::uint32_t>(c)) << s << " " << c;
    }
  EXPECT_EQ(layout.payload_size, 160u + kPayloadPadding);

  const std::vector<std::uint8_t> p = Write(layout, e);
  const std::uint16_t lanes[3] = {1, 0, 2}, positions[3] = {1, 0, 2};
  for (int l = 0; l < 3; ++l) EXPECT_EQ(At<std::uint16_t>(p, 2 * l), lanes[l]) << l;
  for (int a = 0; a < 3; ++a) EXPECT_EQ(At<std::uint16_t>(p, 16 + 2 * a), positions[a]) << a;
  EXPECT_EQ(At<float>(p, 32), 2.0f);    // a1: its step (the segment gains are the sampler's)
  EXPECT_EQ(At<float>(p, 36), 0.25f);   // a0
  EXPECT_EQ(At<float>(p, 40), 1.0f);    // a2
  // Bases by value position.
  EXPECT_EQ(At<float>(p, 48), 2.0f * (100 + (1 << 19)));  // a1
  EXPECT_EQ(At<float>(p, 52), 0.25f * (-3 + 4));          // a0: (bias + 2^(3-1)) step
  EXPECT_EQ(At<float>(p, 56), 7.0f);                      // a2: width 0, the bias
  // Approximation lanes hold q - bias - 2^(w-1) (0 for width 0).
  EXPECT_EQ(At<std::int32_t>(p, 64), -(1 << 19));
  EXPECT_EQ(At<std::int32_t>(p, 68), (1 << 19) - 1);
  EXPECT_EQ(At<std::int32_t>(p, 72), 5000 - 100 - (1 << 19));
  EXPECT_EQ(At<std::int16_t>(p, 80), -4);
  EXPECT_EQ(At<std::int16_t>(p, 82), 3);
  EXPECT_EQ(At<std::int16_t>(p, 84), 0);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(p[96 + i], 0) << i;
  // Details are stored as they are; a width-0 segment holds zeros.
  EXPECT_EQ(At<std::int32_t>(p, 112), 0);
  EXPECT_EQ(At<std::int32_t>(p, 116), 0);
  EXPECT_EQ(At<std::int16_t>(p, 128), -512);
  EXPECT_EQ(At<std::int16_t>(p, 130), 511);
  EXPECT_EQ(static_cast<std::int8_t>(p[144]), -128);
  EXPECT_EQ(static_cast<std::int8_t>(p[145]), 127);
  EXPECT_EQ(CheckPlanes(layout, e, kBegin, kGain, p.data()), "");
}

TEST(CoefficientPlanes, ReadBackEqualsWhatWasWritten) {
  const std::vector<AnimatedEntry> e = Entries();
  const PlaneLayout layout = ComputePlaneLayout(e, 1, kBegin, 1);
  const std::vector<std::uint8_t> p = Write(layout, e);
  for (int a = 0; a < 3; ++a) {
    std::int32_t q[5];
    ReadSignalLanes(layout, e, a, kBegin, p.data(), q);
    for (int i = 0; i < 5; ++i) EXPECT_EQ(q[i], kQ[a][i]) << "signal " << a << " coefficient " << i;
  }
}

TEST(CoefficientPlanes, ValuesThatDoNotFitTheirWidthAreRefused) {
  const std::vector<AnimatedEntry> e = Entries();
  const PlaneLayout layout = ComputePlaneLayout(e, 1, kBegin, 1);
  std::vector<std::uint8_t> p(layout.payload_size, 0);
  const std::int32_t wide_detail[5] = {-3, 4, 1, 512, 0};  // 512 needs 11 bits, width is 10
  EXPECT_FALSE(WriteSignalLanes(layout, e, 0, kBegin, wide_detail, p.data()));
  const std::int32_t below_bias[5] = {-4, 0, 0, 0, 0};
  EXPECT_FALSE(WriteSignalLanes(layout, e, 0, kBegin, below_bias, p.data()));
  const std::int32_t not_the_bias[5] = {8, 7, 7, 0, 0};  // width 0: every approximation q is the bias
  EXPECT_FALSE(WriteSignalLanes(layout, e, 2, kBegin, not_the_bias, p.data()));
}

TEST(CoefficientPlanes, CheckNamesEveryInconsistency) {
  const std::vector<AnimatedEntry> e = Entries();
  const PlaneLayout layout = ComputePlaneLayout(e, 1, kBegin, 1);
  const std::vector<std::uint8_t> good = Write(layout, e);
  auto check = [&](std::size_t offset, std::uint8_t value) {
    std::vector<std::uint8_t> p = good;
    p[offset] = value;
    return CheckPlanes(layout, e, kBegin, kGain, p.data());
  };
  EXPECT_NE(check(0, 2).find("lane table entry 0"), std::string::npos);
  EXPECT_NE(check(16, 0).find("value position of animated signal 0 is 0, expected 1"), std::string::npos);
  EXPECT_NE(check(33, 0x7F).find("scale of lane 0"), std::string::npos);
  EXPECT_NE(check(53, 0x11).find("base of animated signal 0"), std::string::npos);
  // a0's int16 lanes hold [-4, 3] in segment 0 (width 3) and [-512, 511] in segment 1 (width 10).
  EXPECT_NE(check(80, 4).find("does not fit its width 3"), std::string::npos);
  EXPECT_NE(check(129, 0x7F).find("does not fit its width 10"), std::string::npos);
  EXPECT_EQ(check(80, 0xFD), "");  // -3 fits
  // A width-0 segment of a signal with lanes must hold zeros.
  EXPECT_NE(check(112, 1).find("segment 1 of animated signal 1 does not fit its width 0"), std::string::npos);
  EXPECT_NE(check(97, 1).find("segment 0 of animated signal 2 does not fit its width 0"), std::string::npos);
}

// The format's rule: a lane size with fewer than kMinLanesPerSize signals
// joins the next wider size in use (the narrowest first).
TEST(CoefficientPlanes, SmallLaneSizesJoinTheNextWiderOne) {
  auto entries = [](int wide, int mid, int narrow) {
    std::vector<AnimatedEntry> e;
    for (int i = 0; i < wide + mid + narrow; ++i) {
      AnimatedEntry a{};
      a.step = 1.0f, a.width[0] = i < wide ? 20 : i < wide + mid ? 12 : 5;
      e.push_back(a);
    }
    return e;
  };
  const auto lanes = [](const PlaneLayout& l) { return std::vector<std::uint32_t>{l.plane[0][0].lanes, l.plane[0][1].lanes, l.plane[0][2].lanes}; };
  using V = std::vector<std::uint32_t>;
  EXPECT_EQ(lanes(ComputePlaneLayout(entries(2, 9, 8), 1, kBegin)), (V{2, 9, 8}));   // each size has enough, or is the widest
  EXPECT_EQ(lanes(ComputePlaneLayout(entries(2, 9, 7), 1, kBegin)), (V{2, 16, 0}));  // 7 narrow join the 16-bit lanes
  EXPECT_EQ(lanes(ComputePlaneLayout(entries(2, 3, 4), 1, kBegin)), (V{9, 0, 0}));   // 8- into 16-bit, then those 7 into 32-bit
  EXPECT_EQ(lanes(ComputePlaneLayout(entries(2, 0, 3), 1, kBegin)), (V{5, 0, 0}));   // past an unused size
  EXPECT_EQ(lanes(ComputePlaneLayout(entries(0, 0, 3), 1, kBegin)), (V{0, 0, 3}));   // no wider size in use: stays
  const std::vector<AnimatedEntry> e = entries(2, 3, 4);
  const PlaneLayout layout = ComputePlaneLayout(e, 1, kBegin);
  for (const AnimatedEntry& a : e) EXPECT_EQ(SignalLaneClass(layout, a), 0);
}

}  // namespace
}  // namespace wavanim::wclip
