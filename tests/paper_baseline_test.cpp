// The paper's codec baseline (docs/compression.md#paper-coding): the token
// count of its run-length coding, and its rate-distortion behaviour.
#include <gtest/gtest.h>

#include "wavanim/bake/codec/paper_baseline.h"
#include "wavanim/bake/synthetic_walk.h"

namespace wavanim {
namespace {

TEST(PaperBaseline, TokensAreValuesZeroRunsAndAnEndOfSignal) {
  EXPECT_EQ(PaperTokenCount({}), 1u);                     // end of signal only
  EXPECT_EQ(PaperTokenCount({0, 0, 0, 0, 0}), 1u);        // trailing zeros ride on it
  EXPECT_EQ(PaperTokenCount({5, 0, 0, 0, 7, 0, 0}), 4u);  // 5, run of 3, 7, end
  EXPECT_EQ(PaperTokenCount({0, 0, 3}), 3u);              // run of 2, 3, end
  std::vector<std::int32_t> long_run(40000, 0);
  long_run.push_back(1);
  EXPECT_EQ(PaperTokenCount(long_run), 4u);  // run of 32767, run of 7233, 1, end
}

TEST(PaperBaseline, FewerCoefficientsGiveFewerBytesAndLargerErrors) {
  SyntheticWalkOptions options;
  options.frames = 240;
  const ImportedClip walk = MakeSyntheticWalk(options);
  const PaperCodingResult all = PaperCompress(walk.clip, static_cast<std::size_t>(-1), 7);
  EXPECT_EQ(all.kept, all.coefficients);
  // Keeping everything leaves only the 16-bit quantisation.
  EXPECT_LT(all.error.positional_distortion_cm, 0.01);
  double previous_error = all.error.positional_distortion_cm;
  std::size_t previous_bytes = all.bytes;
  // (The walk is smooth: about a tenth of its coefficients are nonzero.)
  for (const std::size_t divisor : {16, 32, 64, 192}) {
    const PaperCodingResult r = PaperCompress(walk.clip, all.coefficients / divisor, 7);
    EXPECT_EQ(r.kept, all.coefficients / divisor);
    EXPECT_LT(r.bytes, previous_bytes) << "1/" << divisor;
    EXPECT_GT(r.error.positional_distortion_cm, previous_error) << "1/" << divisor;
    previous_bytes = r.bytes, previous_error = r.error.positional_distortion_cm;
  }
  // Nothing kept: every signal is one end-of-signal token and its scale.
  const PaperCodingResult none = PaperCompress(walk.clip, 0, 7);
  EXPECT_EQ(none.bytes, 16 + (4 + 2) * (all.coefficients / walk.clip.frame_count));
}

// Algorithm 1 moves kept coefficients between signals: the count stays, e_p
// does not grow (and drops on the walk), the same seed gives the same result.
TEST(PaperBaseline, OptimizedSelectionKeepsTheCountAndLowersPositionalDistortion) {
  SyntheticWalkOptions options;
  options.frames = 64;
  const ImportedClip walk = MakeSyntheticWalk(options);
  const std::size_t kept = walk.clip.frame_count * walk.clip.skeleton->channel_count() / 32;
  const PaperCodingResult standard = PaperCompress(walk.clip, kept, 7);
  PaperSearchStats stats;
  const PaperCodingResult optimized = PaperCompressOptimized(walk.clip, kept, 7, {}, 1, &stats);
  EXPECT_EQ(optimized.kept, standard.kept);
  EXPECT_LT(optimized.error.positional_distortion_cm, standard.error.positional_distortion_cm);
  EXPECT_GT(stats.steps, 10);
  const PaperCodingResult again = PaperCompressOptimized(walk.clip, kept, 7, {}, 1);
  EXPECT_EQ(again.bytes, optimized.bytes);
  EXPECT_EQ(again.error.positional_distortion_cm, optimized.error.positional_distortion_cm);
}

}  // namespace
}  // namespace wavanim
