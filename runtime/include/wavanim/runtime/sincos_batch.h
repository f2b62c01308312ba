// Sine and cosine of many floats at once, branch-free so that the compiler
// vectorises the loop (docs/runtime.md#signals). The sampler converts three
// Euler angles per joint; one libm sincosf per angle cost more than decoding
// the coefficients.
//
// x = k * pi/2 + r with k = round(x * 2/pi) and r in [-pi/4, pi/4] (pi/2 split
// in three parts, Cody-Waite, so r is exact to float rounding for |x| up to
// ~10^4), then the minimax polynomials of Cephes' sinf/cosf on r, and the
// quadrant k mod 4 picks and signs them. Error <= 2e-7 absolute for
// |x| <= 100 (tested against std::sin / std::cos); |x| must stay below 2^22.
#pragma once

#include <cstdint>

namespace wavanim {

inline void SinCosBatch(const float* x, float* sine, float* cosine, int count) {
  for (int i = 0; i < count; ++i) {
    const float t = x[i] * 0.636619772f;  // 2 / pi
    const float k = (t + 12582912.0f) - 12582912.0f;  // round to nearest (1.5 * 2^23)
    const float r = ((x[i] - k * 1.5703125f) - k * 4.837512969970703125e-4f) - k * 7.54978995489188216e-8f;
    const float r2 = r * r;
    const float s = r + r * r2 * (-1.6666654611e-1f + r2 * (8.3321608736e-3f + r2 * -1.9515295891e-4f));
    const float c = 1.0f - 0.5f * r2 + r2 * r2 * (4.166664568298827e-2f + r2 * (-1.388731625493765e-3f + r2 * 2.443315711809948e-5f));
    const auto q = static_cast<std::int32_t>(k);
    const bool swap = (q & 1) != 0;
    const float sin_r = swap ? c : s, cos_r = swap ? s : c;
    sine[i] = (q & 2) ? -sin_r : sin_r;
    cosine[i] = ((q + 1) & 2) ? -cos_r : cos_r;
  }
}

}  // namespace wavanim
