// The compact (range-coded) .wclip: the binarisations round-trip exactly, a
// compact file expands to the very bytes a packed bake writes, and the reader
// names what is wrong in a corrupt file.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <random>

#include "codec_support.h"
#include "wavanim/bake/codec/coefficient_prediction.h"
#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/codec/range_encoder.h"
#include "wavanim/bake/codec/wavelet_clip_writer.h"
#include "wavanim/runtime/compact_clip.h"
#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/wavelet.h"

namespace wavanim {
namespace {

using testing::Walk;

TEST(RangeCoding, FloatsRoundTripExactlyAndCoarseOnesAreCheap) {
  std::mt19937 rng(7);
  std::vector<float> values = {1.0f, -1.0f, 0.5f, 3.0e38f, -1.0e-45f /* smallest denormal */, 1.17549435e-38f, 0.1f, 1234.5678f};
  while (values.size() < 2000) {
    const float v = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
    if (std::isfinite(v)) values.push_back(v);
  }
  rc::RangeEncoder encoder;
  FloatModels m;
  for (float v : values) {
    float out;
    ASSERT_TRUE(CodeFloat(encoder, m, v, &out));
  }
  const std::string bytes = encoder.Finish();
  rc::RangeDecoder decoder(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  FloatModels dm;
  for (float v : values) {
    float out;
    ASSERT_TRUE(CodeFloat(decoder, dm, 0.0f, &out));
    ASSERT_EQ(std::bit_cast<std::uint32_t>(out), std::bit_cast<std::uint32_t>(v)) << v;
  }
  EXPECT_FALSE(decoder.overrun());

  // Values on a 2^-12 grid below 1 take about a byte and a half, where
  // full-precision ones take more than three.
  auto coded_size = [](const std::vector<float>& v) {
    rc::RangeEncoder e;
    FloatModels fm;
    for (float x : v) {
      float out;
      CodeFloat(e, fm, x, &out);
    }
    return static_cast<double>(e.Finish().size()) / v.size();
  };
  std::vector<float> coarse, fine;
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < 1000; ++i) {
    const float x = unit(rng);
    coarse.push_back(std::round(x * 4096.0f) / 4096.0f);
    fine.push_back(x);
  }
  EXPECT_LT(coded_size(coarse), 1.8);
  EXPECT_GT(coded_size(fine), 3.0);
  // Negative zero is coded as zero.
  rc::RangeEncoder z;
  FloatModels zm;
  float out = 1.0f;
  CodeFloat(z, zm, -0.0f, &out);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(out), 0u);
}

// An encoder restored from a saved state and the finished stream of the
// coding that passed through it codes on to the same bytes, wherever the
// state was saved (mid-carry included: runs of 0xFF held back).
TEST(RangeCoding, AnEncoderResumesFromASavedState) {
  std::mt19937 rng(5);
  std::vector<int> bits(20000);
  for (int& b : bits) b = (rng() % 100) < 97 ? 1 : static_cast<int>(rng() & 1);  // long skewed runs make carries
  auto code = [&](rc::RangeEncoder& e, rc::AdaptiveBit* models, std::size_t from) {
    for (std::size_t i = from; i < bits.size(); ++i) {
      if (i % 7 == 0) e.Direct(bits[i]);
      else e.Bit(models[i % 5], bits[i]);
    }
  };
  rc::AdaptiveBit models[5];
  rc::RangeEncoder whole;
  std::vector<rc::RangeEncoder::State> states;
  std::vector<std::array<rc::AdaptiveBit, 5>> saved_models;
  for (std::size_t i = 0; i < bits.size(); ++i) {
    if (i % 997 == 0) {
      states.push_back(whole.Save());
      saved_models.push_back({models[0], models[1], models[2], models[3], models[4]});
    }
    if (i % 7 == 0) whole.Direct(bits[i]);
    else whole.Bit(models[i % 5], bits[i]);
  }
  const std::string stream = whole.Finish();
  for (std::size_t k = 0; k < states.size(); ++k) {
    rc::RangeEncoder resumed;
    resumed.Restore(states[k], stream);
    rc::AdaptiveBit m[5];
    for (int j = 0; j < 5; ++j) m[j] = saved_models[k][j];
    code(resumed, m, 997 * k);
    EXPECT_EQ(resumed.Finish(), stream) << "resumed at decision " << 997 * k;
  }
}

// Codes `values` (with grid hints) as a list of repeatable grid floats, as the
// table stream codes a kind's constants; checks they decode bit for bit and
// returns the stream size.
std::size_t ExpectGridListRoundTrips(const std::vector<float>& values, const std::vector<int>& hints) {
  rc::RangeEncoder encoder;
  GridFloatModels m;
  RepeatModels r;
  std::vector<float> earlier;
  for (std::size_t i = 0; i < values.size(); ++i) {
    float out;
    EXPECT_TRUE(CodeRepeatable(encoder, r, earlier.data(), static_cast<int>(i), values[i], &out,
                               [&](float in, float* o) { return CodeGridFloat(encoder, m, in, hints[i], o); }));
    earlier.push_back(out);
  }
  const std::string bytes = encoder.Finish();
  rc::RangeDecoder decoder(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  GridFloatModels dm;
  RepeatModels dr;
  std::vector<float> decoded;
  for (std::size_t i = 0; i < values.size(); ++i) {
    float out = 12345.0f;
    EXPECT_TRUE(CodeRepeatable(decoder, dr, decoded.data(), static_cast<int>(i), 0.0f, &out,
                               [&](float in, float* o) { return CodeGridFloat(decoder, dm, in, 7, o); }));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(out), std::bit_cast<std::uint32_t>(values[i] == 0.0f ? 0.0f : values[i])) << i << ": " << values[i];
    decoded.push_back(out);
  }
  EXPECT_FALSE(decoder.overrun());
  return bytes.size();
}

TEST(RangeCoding, GridFloatsAndRepeatsRoundTripExactly) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  // Values on their hinted grid, values off it (any float: the hint is not
  // trusted), zeros, extremes, and repeats of earlier magnitudes with either sign.
  std::vector<float> values;
  std::vector<int> hints;
  for (int i = 0; i < 600; ++i) {
    const int grid = -20 + static_cast<int>(rng() % 12);
    float v;
    switch (rng() % 6) {
      case 0: v = 0.0f; break;
      case 1: v = std::bit_cast<float>(static_cast<std::uint32_t>(rng())); if (!std::isfinite(v)) v = 1.5f; break;
      case 2: v = values.empty() ? 1.0f : ((rng() & 1) ? -1.0f : 1.0f) * values[rng() % values.size()]; break;
      default: v = static_cast<float>(std::ldexp(std::round(std::ldexp(unit(rng), -grid)), grid)); break;
    }
    values.push_back(v);
    hints.push_back(rng() % 5 == 0 ? WaveletClipContents::Signal::kNoGrid : grid);
  }
  for (float v : {3.0e38f, -1.0e-45f, 1.17549435e-38f, 16777215.0f, -0.0f}) values.push_back(v), hints.push_back(-3);
  ExpectGridListRoundTrips(values, hints);

  // A mirrored list (the second half repeats the first with some signs
  // flipped, as the constants of a left and a right limb) costs little more
  // than its first half; values on one grid cost their bits, not the odd
  // mantissa's varying exponent.
  std::vector<float> half, mirrored;
  for (int i = 0; i < 100; ++i) half.push_back(static_cast<float>(std::ldexp(std::round(std::ldexp(unit(rng), 14)), -14)));
  mirrored = half;
  for (int i = 0; i < 100; ++i) mirrored.push_back(i % 3 == 0 ? -half[i] : half[i]);
  const std::size_t first = ExpectGridListRoundTrips(half, std::vector<int>(half.size(), -14));
  const std::size_t both = ExpectGridListRoundTrips(mirrored, std::vector<int>(mirrored.size(), -14));
  EXPECT_LT(both, first + 30) << first;
  std::vector<float> grid;
  for (int i = 0; i < 400; ++i) grid.push_back(static_cast<float>(std::ldexp(std::round(std::ldexp(unit(rng), 14)), -14)));
  rc::RangeEncoder plain;
  FloatModels fm;
  for (float x : grid) {
    float out;
    CodeFloat(plain, fm, x, &out);
  }
  EXPECT_LT(ExpectGridListRoundTrips(grid, std::vector<int>(grid.size(), -14)), 0.95 * plain.Finish().size());

  // A decoder refuses a repeat of a distance beyond the list.
  rc::RangeEncoder bad;
  RepeatModels br;
  const float list[1] = {2.0f};
  float out;
  bad.Bit(br.repeat, 1);  // "repeat" ...
  std::int64_t ignored;
  CodeSigned(bad, br.distance, 5, &ignored);  // ... of the 6th value back, in a list of one
  const std::string bytes = bad.Finish();
  rc::RangeDecoder d(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  RepeatModels dr;
  GridFloatModels gm;
  EXPECT_FALSE(CodeRepeatable(d, dr, list, 1, 0.0f, &out, [&](float in, float* o) { return CodeGridFloat(d, gm, in, 0, o); }));
}

// Codes `signals` as one block with the predictions ChoosePredictions picks
// (or `forced`, when given, for every signal but the first), decodes them and
// checks values and predictions come back exactly; returns the stream size.
std::size_t ExpectBlockRoundTrips(const std::vector<std::vector<std::int32_t>>& signals, const int* begin, int levels,
                                  const SegmentPrediction* forced = nullptr) {
  std::vector<const std::int32_t*> pointers;
  for (const auto& q : signals) pointers.push_back(q.data());
  rc::RangeEncoder encoder;
  CoefficientModels models;
  std::vector<std::array<SegmentPrediction, wclip::kMaxSegments>> chosen(signals.size());
  for (std::size_t a = 0; a < signals.size(); ++a) {
    if (forced && a > 0) std::copy(forced, forced + levels + 1, chosen[a].begin());
    else ChoosePredictions(pointers, static_cast<int>(a), 0, begin, levels + 1, chosen[a].data());
    std::vector<std::int32_t> q = signals[a];
    const int available = static_cast<int>(a);  // one block
    EXPECT_TRUE(CodeCoefficients(encoder, models, q.data(), begin, levels + 1, chosen[a].data(), available,
                                 [&](int d) { return pointers[a - d]; }));
    EXPECT_EQ(q, signals[a]);
  }
  const std::string bytes = encoder.Finish();
  rc::RangeDecoder decoder(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  CoefficientModels decoder_models;
  std::vector<std::vector<std::int32_t>> out(signals.size(), std::vector<std::int32_t>(signals[0].size(), 12345));
  for (std::size_t a = 0; a < signals.size(); ++a) {
    SegmentPrediction decoded[wclip::kMaxSegments];
    const int available = static_cast<int>(a);  // one block
    EXPECT_TRUE(CodeCoefficients(decoder, decoder_models, out[a].data(), begin, levels + 1, decoded, available,
                                 [&](int d) -> const std::int32_t* { return out[a - d].data(); }));
    EXPECT_EQ(out[a], signals[a]) << "signal " << a << " of " << signals[0].size() << " values, " << levels << " levels";
    for (int s = 0; s <= levels; ++s) {
      EXPECT_EQ(decoded[s].distance, chosen[a][s].distance) << a << " " << s;
      EXPECT_EQ(decoded[s].weight, chosen[a][s].weight) << a << " " << s;
    }
  }
  EXPECT_FALSE(decoder.overrun());
  return bytes.size();
}

TEST(RangeCoding, CoefficientsOfABlockRoundTripWithSharedModelsAndPredictions) {
  std::mt19937 rng(11);
  for (const int n : {1, 2, 7, 64, 301}) {
    for (const int levels : {0, 1, 3, 7}) {
      if (levels > wavelet::LevelCount(n)) continue;
      int begin[wclip::kMaxSegments + 1];
      wclip::SegmentBegins(n, levels, begin);
      // Mostly small, some zero runs, a few near the 2^30 limit (approximations
      // as differences too); then 20 signals that follow
      // a smooth one, scaled and with noise, so that predictions are chosen.
      std::vector<std::vector<std::int32_t>> signals(5, std::vector<std::int32_t>(n));
      for (std::size_t a = 0; a < signals.size(); ++a)
        for (int i = 0; i < n; ++i) {
          const int kind = static_cast<int>(rng() % 10);
          const std::int32_t big = (1 << 29) - 1;
          signals[a][i] = kind < 4 ? 0 : kind < 8 ? static_cast<std::int32_t>(rng() % 9) - 4 : kind == 8 ? big : -big;
        }
      std::vector<std::int32_t> smooth(n);
      for (int i = 0; i < n; ++i) smooth[i] = static_cast<std::int32_t>(std::lround(40000.0 * std::sin(0.05 * i) + (rng() % 2001) - 1000.0));
      for (int a = 0; a < 20; ++a) {
        std::vector<std::int32_t> q(n);
        const double scale = (a % 7 - 3) * 0.37;
        for (int i = 0; i < n; ++i) q[i] = static_cast<std::int32_t>(std::lround(scale * smooth[i])) + static_cast<std::int32_t>(rng() % 21) - 10;
        signals.push_back(q);
      }
      ExpectBlockRoundTrips(signals, begin, levels);
      // Every segment predicted, with the extreme weights.
      for (const int weight : {kMaxPredictionWeight, -kMaxPredictionWeight, 1, -1}) {
        std::vector<std::vector<std::int32_t>> pair = {signals[1], signals[0]};
        SegmentPrediction forced[wclip::kMaxSegments];
        for (int s = 0; s <= levels; ++s) forced[s] = {1, weight};
        for (auto& v : pair[0]) v /= 256;  // reference differences below 2^22, so |k x| < 2^27
        for (auto& v : pair[1]) v /= 4;    // and residuals below 2^28 + 2^27
        ExpectBlockRoundTrips(pair, begin, levels, forced);
      }
    }
  }
}

// ChoosePredictions names the signal a segment follows and its weight, and
// the prediction makes the block smaller; a signal unrelated to all before it
// is not predicted.
TEST(RangeCoding, PredictionFindsTheSignalASegmentFollows) {
  std::mt19937 rng(5);
  const int n = 240, levels = 1;
  int begin[wclip::kMaxSegments + 1];
  wclip::SegmentBegins(n, levels, begin);
  auto noise = [&](int amplitude) { return static_cast<std::int32_t>(rng() % (2 * amplitude + 1)) - amplitude; };
  std::vector<std::vector<std::int32_t>> signals(6, std::vector<std::int32_t>(n));
  for (int a = 0; a < 6; ++a)
    for (int i = 0; i < n; ++i) signals[a][i] = static_cast<std::int32_t>(std::lround(3000.0 * std::sin(0.1 * i + a))) + noise(300);
  // Signal 6 is 1.5 × signal 2 (4 signals back) plus small noise.
  std::vector<std::int32_t> follower(n);
  for (int i = 0; i < n; ++i) follower[i] = static_cast<std::int32_t>(std::lround(1.5 * signals[2][i])) + noise(2);
  signals.push_back(follower);
  // Signal 7: noise independent of all before it.
  std::vector<std::int32_t> unrelated(n);
  for (std::int32_t& v : unrelated) v = noise(3000);
  signals.push_back(unrelated);
  std::vector<const std::int32_t*> pointers;
  for (const auto& q : signals) pointers.push_back(q.data());
  SegmentPrediction p[wclip::kMaxSegments];
  ChoosePredictions(pointers, 6, 0, begin, levels + 1, p);
  for (int s = 0; s <= levels; ++s) {
    EXPECT_EQ(p[s].distance, 4) << s;
    EXPECT_NEAR(p[s].weight, 48, 1) << s;  // 1.5 in units of 2^-5
  }
  ChoosePredictions(pointers, 0, 0, begin, levels + 1, p);
  for (int s = 0; s <= levels; ++s) EXPECT_EQ(p[s].distance, 0);
  ChoosePredictions(pointers, 7, 0, begin, levels + 1, p);
  for (int s = 0; s <= levels; ++s) EXPECT_EQ(p[s].distance, 0) << s << " " << p[s].weight;

  // A chooser kept across changes (as the bake's search keeps one) chooses
  // what a fresh one does.
  PredictionChooser kept;
  for (int round = 0; round < 6; ++round) {
    if (round > 0) signals[(round * 3) % signals.size()][rng() % n] += static_cast<std::int32_t>(rng() % 41) - 20;
    std::vector<const std::int32_t*> now;
    for (const auto& q : signals) now.push_back(q.data());
    kept.Update(now, n, begin, levels + 1);
    for (int a = 0; a < static_cast<int>(signals.size()); ++a) {
      SegmentPrediction cached[wclip::kMaxSegments], fresh[wclip::kMaxSegments];
      kept.Choose(a, 0, cached);
      ChoosePredictions(now, a, 0, begin, levels + 1, fresh);
      for (int s = 0; s <= levels; ++s) {
        EXPECT_EQ(cached[s].distance, fresh[s].distance) << round << " " << a << " " << s;
        EXPECT_EQ(cached[s].weight, fresh[s].weight) << round << " " << a << " " << s;
      }
    }
  }

  const std::size_t predicted = ExpectBlockRoundTrips(signals, begin, levels);
  SegmentPrediction none[wclip::kMaxSegments];
  const std::size_t plain = ExpectBlockRoundTrips(signals, begin, levels, none);
  EXPECT_LT(predicted, plain);
}

// A compact bake and a packed bake of the same clip at the same fixed
// tolerance: the compact file expands to the packed file, byte for byte.
TEST(CompactClip, ExpandsToThePackedBakeByteForByte) {
  const ImportedClip walk = Walk(200);
  for (const bool feet : {false, true}) {
    for (const bool skeleton : {false, true}) {
      BakeSettings s;
      s.fixed_tolerance_cm = 0.02;
      s.embed_skeleton = skeleton;
      if (feet) s.foot_joints = DetectFeet(*walk.clip.skeleton);
      s.coding = ClipCoding::kRange;
      const std::string compact = BakeWaveletClip(walk.clip, s).bytes;
      s.coding = ClipCoding::kPacked;
      const std::string packed = BakeWaveletClip(walk.clip, s).bytes;
      ASSERT_TRUE(IsCompactClip({reinterpret_cast<const std::byte*>(compact.data()), compact.size()}));
      if (!skeleton) {  // (the skeleton section is stored as is)
        EXPECT_LT(compact.size() * 2, packed.size());
      }
      std::vector<std::byte> expanded(packed.size() + 16);
      std::byte* aligned = expanded.data() + (16 - reinterpret_cast<std::uintptr_t>(expanded.data()) % 16) % 16;
      for (const std::size_t kept : {std::size_t{1} << 24, std::size_t{0}}) {  // coefficients kept from Parse, or decoded again
        CompactClipReader reader(kept);
        ASSERT_EQ(reader.Parse({reinterpret_cast<const std::byte*>(compact.data()), compact.size()}), "");
        ASSERT_EQ(reader.expanded_size(), packed.size());
        ASSERT_EQ(reader.Expand({aligned, packed.size()}), "");
        EXPECT_EQ(std::memcmp(aligned, packed.data(), packed.size()), 0) << "feet " << feet << " skeleton " << skeleton << " kept " << kept;
      }
      // The packed form itself is not mistaken for a compact one, and Load refuses a compact one.
      WaveletClip view;
      std::memcpy(aligned, compact.data(), std::min(compact.size(), packed.size()));
      EXPECT_NE(WaveletClip::Load({aligned, compact.size()}, &view).find("compact"), std::string::npos);
    }
  }
}

TEST(CompactClip, NamesTheFieldOfACorruptHeaderBehindAValidChecksum) {
  const ImportedClip walk = Walk(60);
  BakeSettings s;
  s.fixed_tolerance_cm = 0.01;
  s.coding = ClipCoding::kRange;
  const std::string bytes = BakeWaveletClip(walk.clip, s).bytes;
  auto patched = [&](std::size_t offset, const void* value, std::size_t size) {
    std::string b = bytes;
    std::memcpy(b.data() + offset, value, size);
    const std::uint32_t crc = Crc32(b.data() + 16, b.size() - 16);
    std::memcpy(b.data() + 12, &crc, 4);
    CompactClipReader reader;
    return reader.Parse({reinterpret_cast<const std::byte*>(b.data()), b.size()});
  };
  const std::uint32_t zero = 0, huge = 0x7FFFFFF0u, one = 1;
  const std::uint16_t version = 9;
  const std::uint8_t levels = 9, flags = 0x80;
  const float nan = std::nanf("");
  EXPECT_NE(patched(4, &version, 2).find("version 9"), std::string::npos);
  EXPECT_NE(patched(24, &zero, 4).find("frame count"), std::string::npos);
  EXPECT_NE(patched(28, &nan, 4).find("sample rate"), std::string::npos);
  EXPECT_NE(patched(34, &levels, 1).find("level count"), std::string::npos);
  EXPECT_NE(patched(35, &flags, 1).find("unknown flags"), std::string::npos);
  EXPECT_NE(patched(36, &huge, 4).find("exceed the file"), std::string::npos);
  EXPECT_NE(patched(44, &one, 4).find("annotation size disagrees with the annotation flag"), std::string::npos);
  // One table byte fewer: the blocks no longer add up, or the tables are corrupt.
  wclip::CompactHeader h;
  std::memcpy(&h, bytes.data(), sizeof h);
  const std::uint32_t shorter = h.table_size - 1;
  const std::string e = patched(36, &shorter, 4);
  EXPECT_TRUE(e.find("coefficient blocks") != std::string::npos || e.find("table stream") != std::string::npos) << e;
  std::string bad = bytes;
  bad[13] ^= 1;
  CompactClipReader reader;
  EXPECT_NE(reader.Parse({reinterpret_cast<const std::byte*>(bad.data()), bad.size()}).find("checksum"), std::string::npos);
}

}  // namespace
}  // namespace wavanim
