// Closed-loop rounding of a signal's wavelet coefficients
// (docs/compression.md#closed-loop-rounding).
//
// Rounding each coefficient to its nearest step leaves a sample error that
// sums the errors of every coefficient whose basis function covers the
// sample (at one level an odd sample carries its detail's error plus 9/16,
// 9/16, -1/16, -1/16 of four evens' errors). Choosing the integers for the
// samples instead — minimising the squared error of the reconstruction — lets
// a detail absorb the error of the approximation below it, so the same steps
// give a smaller error and the search takes larger steps at the same target.
// Encoder only: the decoder is unchanged.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace wavanim {

// The synthesis basis functions of the lifting transform for n samples and
// `levels` levels: for coefficient k (layout [s_L | d_L | ... | d_1]), the
// samples a unit of it moves and by how much. Depends on (n, levels) only;
// computed with a few inverse transforms of spaced impulses, O(n) per segment
// and phase.
class SynthesisBasis {
 public:
  struct Entry {
    int frame;
    double weight;
  };
  SynthesisBasis() = default;
  SynthesisBasis(int n, int levels);
  int frame_count() const { return n_; }
  int levels() const { return levels_; }
  std::span<const Entry> Of(int k) const { return {entries_.data() + offset_[k], entries_.data() + offset_[k + 1]}; }

 private:
  int n_ = 0, levels_ = 0;
  std::vector<int> offset_;  // per coefficient, into entries_
  std::vector<Entry> entries_;
};

// Starting from q (the coefficients of `samples` rounded to their steps,
// segment_step[s] for segment s), moves one coefficient at a time by the
// integer that most lowers the squared reconstruction error
// sum_f (synthesis(q * step)_f - samples_f)^2, sweeping all coefficients in
// order until a sweep moves none (at most `max_sweeps`). Deterministic.
// Returns the final squared error.
double RefineRounding(const SynthesisBasis& basis, std::span<const double> samples, const double* segment_step, std::span<std::int32_t> q,
                      int max_sweeps = 4);

}  // namespace wavanim
