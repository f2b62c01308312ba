#include "wavanim/bake/codec/paper_baseline.h"

#include <algorithm>
#include <cmath>
#include <random>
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

namespace {

// The clip's signals, transformed, and the standard selection's mask.
struct Transformed {
  ClipSignals signals;  // values hold the wavelet coefficients
  int levels = 0;
  std::size_t kept = 0;
  std::vector<std::vector<char>> keep;  // per signal, per coefficient
};

Transformed TransformAndSelect(const Clip& clip, std::size_t kept, int levels) {
  const Skeleton& skeleton = *clip.skeleton;
  const int n = clip.frame_count;
  Transformed t;
  t.levels = std::clamp(levels, 0, std::min(wavelet::LevelCount(n), wclip::kMaxSegments - 1));
  t.signals = ExtractSignals(clip);
  const std::vector<double> bone = BoneLengths(skeleton);
  std::vector<double> scratch(n);
  for (ClipSignal& s : t.signals.signals) wavelet::Forward<double>(s.values, scratch, t.levels);

  // Standard selection: the `kept` largest |c| * weight over every signal, ties
  // broken by position so that the choice is deterministic.
  struct Candidate {
    double score;
    int signal, index;
  };
  std::vector<Candidate> all;
  all.reserve(t.signals.signals.size() * static_cast<std::size_t>(n));
  for (int i = 0; i < static_cast<int>(t.signals.signals.size()); ++i) {
    const ClipSignal& s = t.signals.signals[i];
    const double weight = IsTranslation(s.kind) ? 1.0 : bone[s.joint];
    for (int k = 0; k < n; ++k) all.push_back({std::abs(s.values[k]) * weight, i, k});
  }
  t.kept = std::min(kept, all.size());
  auto larger = [](const Candidate& a, const Candidate& b) { return std::tie(b.score, a.signal, a.index) < std::tie(a.score, b.signal, b.index); };
  if (t.kept < all.size()) std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(t.kept), all.end(), larger);
  t.keep.assign(t.signals.signals.size(), std::vector<char>(n, 0));
  for (std::size_t c = 0; c < t.kept; ++c) t.keep[all[c].signal][all[c].index] = 1;
  return t;
}

// One signal's kept coefficients quantised to 16 bits (scale max |c| / 32767)
// and transformed back; its token count (the coding's size) in *tokens.
std::vector<double> DecodeSignal(const std::vector<double>& c, const std::vector<char>& keep, int levels, std::size_t* tokens) {
  const int n = static_cast<int>(c.size());
  double largest = 0;
  for (int k = 0; k < n; ++k)
    if (keep[k]) largest = std::max(largest, std::abs(c[k]));
  const double scale = largest / 32767.0;
  std::vector<std::int32_t> q(n);
  for (int k = 0; k < n; ++k) q[k] = keep[k] && scale > 0 ? static_cast<std::int32_t>(std::lround(c[k] / scale)) : 0;
  if (tokens) *tokens = PaperTokenCount(q);
  std::vector<double> values(n), scratch(n);
  for (int k = 0; k < n; ++k) values[k] = q[k] * scale;
  wavelet::Inverse<double>(values, scratch, levels);
  return values;
}

// Codes and decodes the selection `keep` of the transformed signals.
PaperCodingResult CodeAndDecode(const Clip& clip, const Transformed& t, const ErrorMetricsOptions& metrics) {
  PaperCodingResult out;
  out.coefficients = t.signals.signals.size() * static_cast<std::size_t>(clip.frame_count);
  out.bytes = 16;
  ClipSignals decoded = t.signals;
  for (std::size_t i = 0; i < decoded.signals.size(); ++i) {
    std::size_t tokens = 0;
    decoded.signals[i].values = DecodeSignal(t.signals.signals[i].values, t.keep[i], t.levels, &tokens);
    out.bytes += 4 + 2 * tokens;
    out.kept += static_cast<std::size_t>(std::count(t.keep[i].begin(), t.keep[i].end(), 1));
  }
  out.decoded.skeleton = clip.skeleton;
  out.decoded.sample_rate = clip.sample_rate;
  out.decoded.Allocate(clip.frame_count);
  SignalsToClip(decoded, &out.decoded);
  out.error = MeasureError(clip, out.decoded, metrics);
  return out;
}

}  // namespace

PaperCodingResult PaperCompress(const Clip& clip, std::size_t kept, int levels, const ErrorMetricsOptions& metrics) {
  return CodeAndDecode(clip, TransformAndSelect(clip, kept, levels), metrics);
}

PaperCodingResult PaperCompressOptimized(const Clip& clip, std::size_t kept, int levels, const ErrorMetricsOptions& metrics,
                                         std::uint32_t seed, PaperSearchStats* stats) {
  Transformed t = TransformAndSelect(clip, kept, levels);
  const int n = clip.frame_count, k = static_cast<int>(t.signals.signals.size());
  // m_i: how many of signal i's largest coefficients are kept (the standard
  // selection keeps, within a signal, exactly its m_i largest |c|).
  std::vector<std::vector<int>> order(k);
  std::vector<int> m(k, 0);
  for (int i = 0; i < k; ++i) {
    const std::vector<double>& c = t.signals.signals[i].values;
    order[i].resize(n);
    for (int q = 0; q < n; ++q) order[i][q] = q;
    std::stable_sort(order[i].begin(), order[i].end(), [&c](int a, int b) { return std::abs(c[a]) > std::abs(c[b]); });
    m[i] = static_cast<int>(std::count(t.keep[i].begin(), t.keep[i].end(), 1));
  }
  auto mask = [&](int i, int count) {
    std::vector<char> keep(n, 0);
    for (int q = 0; q < count; ++q) keep[order[i][q]] = 1;
    return keep;
  };
  // The decoded signals and clip of the current m, measured incrementally.
  ClipSignals decoded = t.signals;
  for (int i = 0; i < k; ++i) decoded.signals[i].values = DecodeSignal(t.signals.signals[i].values, mask(i, m[i]), t.levels, nullptr);
  Clip clip_now;
  clip_now.skeleton = clip.skeleton;
  clip_now.sample_rate = clip.sample_rate;
  clip_now.Allocate(n);
  SignalsToClip(decoded, &clip_now);
  const ErrorMeasurer measurer(clip, metrics);
  ErrorMeasurer::Kept kept_state;
  double current = measurer.Measure(clip_now, &kept_state).positional_distortion_cm;
  int evaluations = 1, steps = 0;
  // Writes the channels of signal i's joint from `signals` into the clip.
  auto write_joint = [&](const ClipSignals& signals, int i) {
    ClipSignals joint;
    for (const ClipSignal& s : signals.signals)
      if (s.joint == signals.signals[i].joint) joint.signals.push_back(s);
    SignalsToClip(joint, &clip_now);
  };

  std::mt19937 rng(seed);
  int s = *std::max_element(m.begin(), m.end()) / 2, failures = 0;
  while (s > 0 && k > 1) {
    ++steps;
    const int i = static_cast<int>(rng() % static_cast<std::uint32_t>(k));
    const int delta = std::min(s, m[i]);
    int best = i;
    double best_error = current;
    if (delta > 0) {
      ClipSignals trial = decoded;
      trial.signals[i].values = DecodeSignal(t.signals.signals[i].values, mask(i, m[i] - delta), t.levels, nullptr);
      write_joint(trial, i);
      for (int j = 0; j < k; ++j) {
        if (j == i || m[j] + delta > n) continue;
        const std::vector<double> before = trial.signals[j].values;
        trial.signals[j].values = DecodeSignal(t.signals.signals[j].values, mask(j, m[j] + delta), t.levels, nullptr);
        write_joint(trial, j);
        const double e = measurer.Measure(clip_now, &kept_state).positional_distortion_cm;
        ++evaluations;
        if (e < best_error) best_error = e, best = j;
        trial.signals[j].values = before;
        write_joint(trial, j);
        if (trial.signals[j].joint == trial.signals[i].joint) write_joint(trial, i);
      }
    }
    if (best != i) {
      m[i] -= delta;
      m[best] += delta;
      decoded.signals[i].values = DecodeSignal(t.signals.signals[i].values, mask(i, m[i]), t.levels, nullptr);
      decoded.signals[best].values = DecodeSignal(t.signals.signals[best].values, mask(best, m[best]), t.levels, nullptr);
      write_joint(decoded, i);
      write_joint(decoded, best);
      current = measurer.Measure(clip_now, &kept_state).positional_distortion_cm;
      ++evaluations;
      kept_state.Accept();
      failures = 0;
    } else {
      write_joint(decoded, i);  // undo the trial's reduction of i
      if (++failures >= 10) s /= 2, failures = 0;
    }
  }
  for (int i = 0; i < k; ++i) t.keep[i] = mask(i, m[i]);
  if (stats) stats->steps = steps, stats->evaluations = evaluations;
  return CodeAndDecode(clip, t, metrics);
}

}  // namespace wavanim
