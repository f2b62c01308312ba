#include "wavanim/runtime/wavelet_synthesis.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <memory>
#include <vector>

#include "wavanim/runtime/wavelet.h"

namespace wavanim::wavelet {

namespace {

// A small sparse vector over indices of one level, kept sorted.
struct SparseVector {
  static constexpr int kCapacity = 16;
  int count = 0;
  int index[kCapacity];
  double value[kCapacity];

  void Add(int i, double v) {
    int k = 0;
    while (k < count && index[k] < i) ++k;
    if (k < count && index[k] == i) {
      value[k] += v;
      return;
    }
    assert(count < kCapacity);
    for (int m = count; m > k; --m) index[m] = index[m - 1], value[m] = value[m - 1];
    index[k] = i;
    value[k] = v;
    ++count;
  }
};

}  // namespace

void SynthesisWeights(int n, int levels, int t, SynthesisRow* row) {
  // Lengths of the signal each level splits: m[0] = n, m[l] = ceil(m[l-1] / 2).
  int length[kMaxLevels + 1];
  length[0] = n;
  for (int l = 1; l <= levels; ++l) length[l] = (length[l - 1] + 1) / 2;

  // g: the adjoint at the current level's output (sample positions 0..m-1).
  SparseVector g;
  g.Add(t, 1.0);
  // Detail weights collected finest level first; emitted coarsest first below.
  SparseVector details[kMaxLevels];
  for (int l = 0; l < levels; ++l) {
    const int m = length[l];
    const int evens = (m + 1) / 2, odds = m / 2;
    SparseVector gs, gd;  // over evens / odds
    // Interleave, transposed: out[2i] = s_i, out[2i+1] = o_i.
    SparseVector go;
    for (int k = 0; k < g.count; ++k) {
      const int p = g.index[k];
      if (p % 2 == 0) gs.Add(p / 2, g.value[k]);
      else go.Add(p / 2, g.value[k]);
    }
    // o = d + P(s), transposed.
    for (int k = 0; k < go.count; ++k) {
      gd.Add(go.index[k], go.value[k]);
      int index[4];
      double weight[4];
      const int taps = PredictStencil(go.index[k], evens, index, weight);
      for (int a = 0; a < taps; ++a) gs.Add(index[a], weight[a] * go.value[k]);
    }
    // s = s' - U(d), transposed: g_s' = g_s, g_d -= U^T g_s.
    for (int k = 0; k < gs.count; ++k) {
      int index[2];
      double weight[2];
      const int taps = UpdateStencil(gs.index[k], odds, index, weight);
      for (int a = 0; a < taps; ++a) gd.Add(index[a], -weight[a] * gs.value[k]);
    }
    details[l] = gd;
    g = gs;  // the coarser level's output
  }

  // Emit: approximation (indices 0..), then d_L .. d_1 at their offsets.
  int count = 0;
  for (int k = 0; k < g.count; ++k) {
    row->index[count] = static_cast<std::uint32_t>(g.index[k]);
    row->weight[count++] = static_cast<float>(g.value[k]);
  }
  row->segment_end[0] = static_cast<std::uint8_t>(count);
  for (int s = 1; s <= levels; ++s) {
    const int l = levels - s;  // 0-based level index of d_{l+1}
    const int offset = length[l + 1];
    for (int k = 0; k < details[l].count; ++k) {
      if (details[l].value[k] == 0.0) continue;
      row->index[count] = static_cast<std::uint32_t>(offset + details[l].index[k]);
      row->weight[count++] = static_cast<float>(details[l].value[k]);
    }
    row->segment_end[s] = static_cast<std::uint8_t>(count);
  }
  row->count = count;
}

void MergeSynthesisRows(const SynthesisRow& r0, const SynthesisRow* r1, int segments, SynthesisPairRow* out) {
  int k = 0, a = 0, b = 0;
  for (int s = 0; s < segments; ++s) {
    const int a_end = r0.segment_end[s], b_end = r1 ? r1->segment_end[s] : 0;
    while (a < a_end || b < b_end) {
      const bool take_a = a < a_end && (b >= b_end || r0.index[a] <= r1->index[b]);
      const bool take_b = b < b_end && (a >= a_end || r1->index[b] <= r0.index[a]);
      out->index[k] = take_a ? r0.index[a] : r1->index[b];
      out->weight[0][k] = take_a ? r0.weight[a++] : 0.0f;
      out->weight[1][k] = take_b ? r1->weight[b++] : 0.0f;
      ++k;
    }
    out->segment_end[s] = static_cast<std::uint8_t>(k);
  }
  out->count = k;
}

namespace {

// Canonical rows for one level count: rows for t = kCentre * P + r, r in [0, P),
// P = 2^levels, in a signal long enough that they are all interior.
struct CanonicalRows {
  static constexpr int kCentre = 16;
  int period = 1;
  int n = 0;
  std::vector<SynthesisRow> rows;
};

const CanonicalRows& Canonical(int levels) {
  static const std::array<std::unique_ptr<CanonicalRows>, kMaxTableLevels + 1> tables = [] {
    std::array<std::unique_ptr<CanonicalRows>, kMaxTableLevels + 1> t;
    for (int l = 0; l <= kMaxTableLevels; ++l) {
      auto c = std::make_unique<CanonicalRows>();
      c->period = 1 << l;
      c->n = 2 * CanonicalRows::kCentre * c->period;
      c->rows.resize(c->period);
      for (int r = 0; r < c->period; ++r) SynthesisWeights(c->n, l, CanonicalRows::kCentre * c->period + r, &c->rows[r]);
      t[l] = std::move(c);
    }
    return t;
  }();
  return *tables[levels];
}

// Canonical merged pairs (t, t + 1) for t = kCentre * P + r, r in [0, P),
// their entries stored one pair after another (pair r: entries
// [begin[r], begin[r + 1])).
struct CanonicalPairs {
  std::vector<int> begin;
  std::vector<std::uint32_t> index;
  std::vector<float> weight0, weight1;
  std::vector<std::array<std::uint8_t, kMaxLevels + 1>> segment_end;  // relative to the pair's first entry
};

const CanonicalPairs& CanonicalPair(int levels) {
  static const std::array<std::unique_ptr<CanonicalPairs>, kMaxTableLevels + 1> tables = [] {
    std::array<std::unique_ptr<CanonicalPairs>, kMaxTableLevels + 1> t;
    for (int l = 0; l <= kMaxTableLevels; ++l) {
      const CanonicalRows& rows = Canonical(l);
      auto c = std::make_unique<CanonicalPairs>();
      c->begin.push_back(0);
      for (int r = 0; r < rows.period; ++r) {
        const int at = CanonicalRows::kCentre * rows.period + r;
        SynthesisRow r0, r1;
        SynthesisWeights(rows.n, l, at, &r0);
        SynthesisWeights(rows.n, l, at + 1, &r1);
        const auto merged = std::make_unique<SynthesisPairRow>();
        MergeSynthesisRows(r0, &r1, l + 1, merged.get());
        for (int k = 0; k < merged->count; ++k) {
          c->index.push_back(merged->index[k]);
          c->weight0.push_back(merged->weight[0][k]);
          c->weight1.push_back(merged->weight[1][k]);
        }
        std::array<std::uint8_t, kMaxLevels + 1> end{};
        for (int s = 0; s <= l; ++s) end[s] = merged->segment_end[s];
        c->segment_end.push_back(end);
        c->begin.push_back(static_cast<int>(c->index.size()));
      }
      t[l] = std::move(c);
    }
    return t;
  }();
  return *tables[levels];
}

// Per segment s of a row for `levels` levels of a length-n signal: the
// amount to add to a canonical index of that segment, for a time that lies
// `shift_periods` periods from the canonical one.
void SegmentShifts(int n, int levels, int canonical_n, int shift_periods, int* shift) {
  const int period = 1 << levels;
  int canonical_length[kMaxTableLevels + 2], length[kMaxTableLevels + 2];
  canonical_length[0] = canonical_n, length[0] = n;
  for (int l = 1; l <= levels; ++l) canonical_length[l] = (canonical_length[l - 1] + 1) / 2, length[l] = (length[l - 1] + 1) / 2;
  for (int s = 0; s <= levels; ++s) {
    const int l = s == 0 ? levels : levels - s + 1;          // level of this segment
    const int from = s == 0 ? 0 : canonical_length[l];      // segment start, canonical signal
    const int to = s == 0 ? 0 : length[l];                  // segment start, this signal
    shift[s] = to - from + shift_periods * (period >> l);
  }
}

constexpr int kMargin = 5;  // periods from either end: rows there are all interior

}  // namespace

void SynthesisPairWeightsFast(int n, int levels, int t, SynthesisPairRow* out) {
  const int period = 1 << levels;
  if (levels > kMaxTableLevels || t < kMargin * period || t + 1 >= n - kMargin * period) {
    SynthesisRow r0, r1;
    SynthesisWeightsFast(n, levels, t, &r0);
    SynthesisWeightsFast(n, levels, std::min(t + 1, n - 1), &r1);
    MergeSynthesisRows(r0, &r1, levels + 1, out);
    return;
  }
  const CanonicalPairs& c = CanonicalPair(levels);
  const int q = t / period, r = t % period;
  int shift[kMaxTableLevels + 1];
  SegmentShifts(n, levels, Canonical(levels).n, q - CanonicalRows::kCentre, shift);
  const int first = c.begin[r], count = c.begin[r + 1] - first;
  out->count = count;
  int k = 0;
  for (int s = 0; s <= levels; ++s) {
    const int end = c.segment_end[r][s];
    for (; k < end; ++k) {
      out->index[k] = static_cast<std::uint32_t>(static_cast<int>(c.index[first + k]) + shift[s]);
      out->weight[0][k] = c.weight0[first + k];
      out->weight[1][k] = c.weight1[first + k];
    }
    out->segment_end[s] = static_cast<std::uint8_t>(end);
  }
}

void PrepareSynthesisTables() {
  (void)Canonical(0);
  (void)CanonicalPair(0);
}

// Rows are interior when t is at least kMargin periods from either end
// (tests check the fast path against SynthesisWeights for every t of many n).
void SynthesisWeightsFast(int n, int levels, int t, SynthesisRow* row) {
  const int period = 1 << levels;
  if (levels > kMaxTableLevels || t < kMargin * period || t >= n - kMargin * period) {
    SynthesisWeights(n, levels, t, row);
    return;
  }
  const CanonicalRows& c = Canonical(levels);
  const int q = t / period, r = t % period;
  const SynthesisRow& src = c.rows[r];
  // Segment s covers level l = levels - s + 1 (s >= 1) or the approximation (s = 0,
  // level `levels`); its coefficients move by (q - kCentre) * 2^(levels - l)
  // positions, and the segment itself starts elsewhere in a length-n signal.
  int shift[kMaxTableLevels + 1];
  SegmentShifts(n, levels, c.n, q - CanonicalRows::kCentre, shift);
  row->count = src.count;
  int k = 0;
  for (int s = 0; s <= levels; ++s) {
    for (; k < src.segment_end[s]; ++k) {
      row->index[k] = static_cast<std::uint32_t>(static_cast<int>(src.index[k]) + shift[s]);
      row->weight[k] = src.weight[k];
    }
    row->segment_end[s] = src.segment_end[s];
  }
}

}  // namespace wavanim::wavelet
