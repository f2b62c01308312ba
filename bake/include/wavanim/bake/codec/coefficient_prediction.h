// The encoder's choice of each segment's prediction from an earlier signal
// (runtime/include/wavanim/runtime/coefficient_coding.h, docs/format.md#prediction).
#pragma once

#include <cstdint>
#include <vector>

#include "wavanim/runtime/coefficient_coding.h"

namespace wavanim {

// For signal a of `signals` (each the quantised coefficients of one animated
// entry, all of one length, segments from `begin`), chooses per segment s <
// `segments` the reference among the `available` signals before a and its
// least-squares weight that give the residual series the fewest bits
// (sum of bit lengths: a proxy of the range coder's cost), or no prediction
// unless it saves at least 3 % of them. Deterministic: ties go to the nearest
// reference.
void ChoosePredictions(const std::vector<const std::int32_t*>& signals, int a, int available, const int* begin, int segments,
                       SegmentPrediction* out);

}  // namespace wavanim
