// The source paper's own codec (seed 002 §4), kept as a comparison point for
// the rate–distortion sweeps (docs/compression.md#paper-coding):
//
// - standard selection: of all wavelet coefficients of all signals, keep the
//   K largest by |c| · l, l the length of the bone the signal's joint drives
//   for angles (its longest chain of rest offsets to a leaf, so that zero-length
//   bones still count), 1 for translations; the rest are 0;
// - coding: per signal, coefficients widest basis first, quantised to 16 bits
//   with a per-signal scale (max |c| / 32767), as a stream of 16-bit tokens:
//   a nonzero value, a run of zeros (one token, run length up to 32767), and
//   an end-of-signal token for the trailing zeros.
//
// It is a size model and an in-memory decode (the errors are measured on the
// decoded clip), not an asset format: nothing in the runtime reads it.
#pragma once

#include <cstdint>
#include <vector>

#include "wavanim/bake/metrics.h"
#include "wavanim/runtime/clip.h"

namespace wavanim {

struct PaperCodingResult {
  std::size_t kept = 0;          // nonzero coefficients before quantisation
  std::size_t coefficients = 0;  // k n: all coefficients of all signals
  std::size_t bytes = 0;         // 16 header + per signal 4 (scale) + 2 per token
  Clip decoded;
  ErrorReport error;
};

// Tokens of one signal's quantised coefficients (the coding above).
std::size_t PaperTokenCount(const std::vector<std::int32_t>& q);

// Keeps `kept` coefficients (clamped to [0, k n]) at `levels` wavelet levels
// (clamped to the clip's maximum).
PaperCodingResult PaperCompress(const Clip& clip, std::size_t kept, int levels, const ErrorMetricsOptions& metrics = {});

// The paper's optimized selection (§5, Algorithm 1) of the same number of
// coefficients: start from the standard selection's count m_i per signal
// (signal i keeps its m_i largest coefficients); repeatedly take
// d = min(s, m_i) from a random signal i and give it to the signal j whose
// m_j + d gives the smallest e_p, if that is smaller than now (else a
// failure); after 10 successive failures halve s (first max m / 2); stop at
// s = 0. The kept count never changes; e_p never grows. Deterministic for a
// seed. Each step measures every other signal (incrementally, ErrorMeasurer::Kept).
struct PaperSearchStats {
  int steps = 0, evaluations = 0;
};
PaperCodingResult PaperCompressOptimized(const Clip& clip, std::size_t kept, int levels, const ErrorMetricsOptions& metrics,
                                         std::uint32_t seed, PaperSearchStats* stats = nullptr);

}  // namespace wavanim
