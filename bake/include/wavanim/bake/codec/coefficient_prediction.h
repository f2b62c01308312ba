// The encoder's choice of each segment's prediction from an earlier signal
// of its block (runtime/include/wavanim/runtime/coefficient_coding.h,
// docs/format.md#prediction).
#pragma once

#include <cstdint>
#include <vector>

#include "wavanim/runtime/coefficient_coding.h"
#include "wavanim/runtime/wavelet_clip_format.h"

namespace wavanim {

// For signal a (the quantised coefficients of one animated entry; segments
// from `begin`), chooses per segment the reference among the signals
// [first, a) and the weight that give the residual series the fewest bits
// (sum of bit lengths: a proxy of the range coder's cost) — each reference
// with its least-squares weight rounded to 1/32, then the weights within ±3
// of the best — or no prediction unless it saves at least 3 % of them. Ties
// go to the nearest reference, so the choice is deterministic.
//
// The chooser remembers what it measured for each (signal, reference) pair:
// the bake's search changes one signal per candidate asset, and only the
// pairs that involve a changed signal are measured again. The choice is the
// same as a fresh chooser's (a pair's measure depends on the two signals
// only).
class PredictionChooser {
 public:
  // Takes the signals of the asset about to be written (all n long); notes
  // which changed since the last call (all, when n, the segments or the count
  // changed).
  void Update(const std::vector<const std::int32_t*>& signals, int n, const int* begin, int segments);
  // The predictions of signal a, its block starting at signal `first` <= a.
  void Choose(int a, int first, SegmentPrediction* out);
  // Signal a's version: a number that changes whenever its values change,
  // never given to other values by this chooser (a cache key).
  std::uint64_t version(int a) const { return signals_[a].version; }

 private:
  struct Pair {  // a reference's measure for one segment
    std::int64_t bits = -1;  // of the residuals, -1: not usable
    int weight = 0;
    std::uint64_t reference_version = 0;  // the reference's version it was measured on (0: never)
  };
  struct Signal {
    std::vector<std::int32_t> q;  // the values last seen
    std::uint64_t version = 0;    // changes with q (0: never seen); pairs of older versions are stale
    // Per segment: the series' squared norm, the bits of the plain series.
    double norm[wclip::kMaxSegments] = {};
    std::int64_t plain[wclip::kMaxSegments] = {};
    std::vector<Pair> pairs;  // [reference a - d, d = 1 .. kBlockSignals - 1][segment]
    bool choice_valid = false;
    int choice_first = 0;  // the block start the choice was made for
    SegmentPrediction choice[wclip::kMaxSegments];
  };
  Pair Measure(int a, int reference, int s) const;
  std::int64_t Bits(int a, int reference, int s, int weight) const;

  std::uint64_t next_version_ = 1;
  int n_ = -1, segments_ = 0;
  int begin_[wclip::kMaxSegments + 1] = {};
  std::vector<Signal> signals_;
};

// One signal's predictions with a fresh chooser (for tests and tools).
void ChoosePredictions(const std::vector<const std::int32_t*>& signals, int a, int first, const int* begin, int segments,
                       SegmentPrediction* out);

}  // namespace wavanim
