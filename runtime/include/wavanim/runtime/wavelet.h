// Cubic interpolating biorthogonal wavelets by lifting (docs/wavelets.md).
//
// One level splits a signal x of length m into s (the even samples, ceil(m/2))
// and d (the odd samples, floor(m/2)), then
//   predict: d_i -= P_i(s)   P_i: the cubic through the 4 evens nearest x_{2i+1}
//                                 (-1, 9, 9, -1)/16 inside; one-sided cubics at the
//                                 ends; lower degree when fewer evens exist
//   update:  s_i += (d_{i-1} + d_i) / 4   (a missing neighbour counts as the other one)
// Levels repeat on s until one coefficient is left. Arbitrary n: no padding.
// The result is laid out widest basis first:
//   [ s_L (1) | d_L | d_{L-1} | ... | d_1 ]
// Forward and inverse are O(n). The same predict/update code serves both
// directions, so the codec's encoder and the runtime decoder cannot drift.
#pragma once

#include <span>

namespace wavanim::wavelet {

// Number of levels for a signal of n samples: ceil(log2(n)) (0 for n <= 1).
int LevelCount(int n);

// Length of the approximation after `levels` levels of a length-n signal.
int ApproximationLength(int n, int levels);

// In-place transforms over `levels` levels (-1 or more than LevelCount: all),
// which leave an approximation of ApproximationLength(n, levels) coefficients:
//   [ s_L | d_L | ... | d_1 ],  d_l occupying [ApproximationLength(n, l), ApproximationLength(n, l - 1)).
// `scratch` holds at least x.size() elements.
template <typename T>
void Forward(std::span<T> x, std::span<T> scratch, int levels = -1);
template <typename T>
void Inverse(std::span<T> x, std::span<T> scratch, int levels = -1);

// The update weights of even sample i of a level with `odds` odd samples:
// writes up to 2 (index, weight) pairs, returns how many.
int UpdateStencil(int i, int odds, int* index, double* weight);

// The predict weights for odd sample i of a level with `evens` even samples:
// writes up to 4 (index, weight) pairs, returns how many. Exposed for the
// runtime's point evaluation and for tests.
int PredictStencil(int i, int evens, int* index, double* weight);

}  // namespace wavanim::wavelet
