#include "wavanim/bake/codec/paper_baseline.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "wavanim/bake/codec/clip_signals.h"
#include "wavanim/runtime/wavelet.h"

namespace wavanim {

namespace {

// The length of the bone a joint drives, taken as its longest chain of rest
// offsets down to a leaf: the paper's bone length, except that a zero-length
// bone (CMU's LHipJoint, a root whose first child sits on it) still weighs
// what it moves instead of 0, which would drop its whole subtree first.
std::vector<double> BoneLengths(const Skeleton& skeleton) {
  std::vector<double> length(skeleton.joint_count(), 0.0);
  for (const EndSite& e : skeleton.end_sites) length[e.parent] = std::max(length[e.parent], static_cast<double>(glm::length(e.offset)));
  for (int j = skeleton.joint_count() - 1; j >= 0; --j) {  // children come after their parents
    const int parent = skeleton.joints[j].parent;
    if (parent >= 0) length[parent] = std::max(length[parent], length[j] + static_cast<double>(glm::length(skeleton.joints[j].rest.translation)));
  }
  return length;
}

bool IsTranslation(wclip::SignalKind k) { return k <= wclip::SignalKind::kTranslationZ; }

}  // namespace

std::size_t PaperTokenCount(const std::vector<std::int32_t>& q) {
  std::size_t tokens = 0, run = 0;
  for (const std::int32_t v : q) {
    if (v == 0) {
      if (++run == 32767) tokens += 1, run = 0;  // a full run token
      continue;
    }
    if (run > 0) tokens += 1, run = 0;
    tokens += 1;
  }
  return tokens + 1;  // end of signal (covers any trailing zeros)
}

PaperCodingResult PaperCompress(const Clip& clip, std::size_t kept, int levels, const ErrorMetricsOptions& metrics) {
  const Skeleton& skeleton = *clip.skeleton;
  const int n = clip.frame_count;
  const int L = std::clamp(levels, 0, std::min(wavelet::LevelCount(n), wclip::kMaxSegments - 1));
  ClipSignals signals = ExtractSignals(clip);
  const std::vector<double> bone = BoneLengths(skeleton);
  std::vector<double> scratch(n);
  for (ClipSignal& s : signals.signals) wavelet::Forward<double>(s.values, scratch, L);

  // Standard selection: the `kept` largest |c| * weight over every signal, ties
  // broken by position so that the choice is deterministic.
  struct Candidate {
    double score;
    int signal, index;
  };
  std::vector<Candidate> all;
  all.reserve(signals.signals.size() * static_cast<std::size_t>(n));
  for (int i = 0; i < static_cast<int>(signals.signals.size()); ++i) {
    const ClipSignal& s = signals.signals[i];
    const double weight = IsTranslation(s.kind) ? 1.0 : bone[s.joint];
    for (int k = 0; k < n; ++k) all.push_back({std::abs(s.values[k]) * weight, i, k});
  }
  PaperCodingResult out;
  out.coefficients = all.size();
  out.kept = std::min(kept, all.size());
  auto larger = [](const Candidate& a, const Candidate& b) { return std::tie(b.score, a.signal, a.index) < std::tie(a.score, b.signal, b.index); };
  if (out.kept < all.size()) std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(out.kept), all.end(), larger);
  std::vector<std::vector<char>> keep(signals.signals.size(), std::vector<char>(n, 0));
  for (std::size_t c = 0; c < out.kept; ++c) keep[all[c].signal][all[c].index] = 1;

  // 16-bit coding per signal, then the decode.
  out.bytes = 16;
  std::vector<std::int32_t> q(n);
  for (std::size_t i = 0; i < signals.signals.size(); ++i) {
    std::vector<double>& c = signals.signals[i].values;
    double largest = 0;
    for (int k = 0; k < n; ++k)
      if (keep[i][k]) largest = std::max(largest, std::abs(c[k]));
    const double scale = largest / 32767.0;
    for (int k = 0; k < n; ++k) q[k] = keep[i][k] && scale > 0 ? static_cast<std::int32_t>(std::lround(c[k] / scale)) : 0;
    out.bytes += 4 + 2 * PaperTokenCount(q);
    for (int k = 0; k < n; ++k) c[k] = q[k] * scale;
    wavelet::Inverse<double>(c, scratch, L);
  }
  out.decoded.skeleton = clip.skeleton;
  out.decoded.sample_rate = clip.sample_rate;
  out.decoded.Allocate(n);
  SignalsToClip(signals, &out.decoded);
  out.error = MeasureError(clip, out.decoded, metrics);
  return out;
}

}  // namespace wavanim
