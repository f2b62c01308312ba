// Point evaluation of the inverse wavelet transform (docs/wavelets.md#point-evaluation).
//
// The inverse transform is linear, x = S c, so one reconstructed sample x_t is
// the dot product of row t of S with the coefficients. Row t is sparse: a
// handful of coefficients per level (the synthesis basis functions whose
// support covers t). It depends only on (n, levels, t), never on the signal, so
// a sampler computes it once per sample time and applies it to every channel
// of the clip. It is computed by running the transposed inverse lifting steps
// on the unit vector e_t, finest level to coarsest: O(levels).
#pragma once

#include <cstdint>

namespace wavanim::wavelet {

// Upper bound on the non-zero entries of a row (checked by tests for every
// n <= 5000 and every level count): the predict (4 taps) and update (2 taps)
// stencils keep at most 7 entries per level plus the approximation.
inline constexpr int kMaxLevels = 15;
inline constexpr int kMaxSynthesisTerms = 8 * (kMaxLevels + 1);

struct SynthesisRow {
  // Entries sorted by coefficient index; `segment_end[s]` is the end of the
  // entries of segment s (0 = approximation s_L, 1 = d_L, ..., L = d_1), so
  // segment s holds entries [segment_end[s - 1], segment_end[s]).
  int count = 0;
  std::uint32_t index[kMaxSynthesisTerms];
  float weight[kMaxSynthesisTerms];
  std::uint8_t segment_end[kMaxLevels + 1];
};

// Row t (0 <= t < n) of the synthesis matrix for `levels` levels
// (0 <= levels <= min(LevelCount(n), kMaxLevels)), by the transposed lifting.
void SynthesisWeights(int n, int levels, int t, SynthesisRow* row);

// The same row, fast: away from the ends every stencil is the interior one,
// so row t is row (t mod 2^L) of a precomputed canonical table with its
// indices shifted (by (t - t') / 2^l in the segment of level l). Rows within
// a margin of the ends are computed by SynthesisWeights. Thread-safe; the
// table (for levels <= kMaxTableLevels) is built once per process.
inline constexpr int kMaxTableLevels = 7;
void SynthesisWeightsFast(int n, int levels, int t, SynthesisRow* row);

// The rows of two frames (or one), merged segment by segment on the
// coefficient index so that a sampler reads each coefficient once for both:
// entry k is coefficient index[k] with weight[0][k] in the first row and
// weight[1][k] in the second (0 where a row lacks it).
struct SynthesisPairRow {
  int count = 0;
  std::uint32_t index[2 * kMaxSynthesisTerms];
  float weight[2][2 * kMaxSynthesisTerms];
  std::uint8_t segment_end[kMaxLevels + 1];
};

// Merges r0 and r1 (null: one frame, its weights in weight[0], weight[1] 0)
// over `segments` = levels + 1 segments.
void MergeSynthesisRows(const SynthesisRow& r0, const SynthesisRow* r1, int segments, SynthesisPairRow* out);

// Rows t and min(t + 1, n - 1) merged, as MergeSynthesisRows of the two
// SynthesisWeights rows, fast: away from the ends from a canonical table of
// merged pairs (one per t mod 2^L), shifted as SynthesisWeightsFast shifts.
// A seek samples between two frames: this is one table lookup instead of
// two rows and a merge.
void SynthesisPairWeightsFast(int n, int levels, int t, SynthesisPairRow* out);

// Builds the canonical tables now (WaveletClip::Load calls it), so that the
// first sample of the first clip does not allocate them in a frame.
void PrepareSynthesisTables();

}  // namespace wavanim::wavelet
