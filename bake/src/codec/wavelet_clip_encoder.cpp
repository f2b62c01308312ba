#include "wavanim/bake/codec/wavelet_clip_encoder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>

#include "wavanim/bake/codec/clip_signals.h"
#include "wavanim/bake/codec/closed_loop_rounding.h"
#include "wavanim/bake/codec/coefficient_prediction.h"
#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/codec/reference_decoder.h"
#include "wavanim/runtime/resident_clip_builder.h"
#include "wavanim/bake/codec/wavelet_clip_writer.h"
#include "wavanim/base/error.h"
#include "wavanim/runtime/coefficient_planes.h"
#include "wavanim/runtime/wavelet.h"

namespace wavanim {

double RawClipBytes(const Clip& clip) { return 4.0 * clip.frame_count * clip.channel_count(); }

namespace {

// Everything about a clip that does not depend on the tolerance.
struct PreparedSignal {
  int joint = 0;
  wclip::SignalKind kind = wclip::SignalKind::kTranslationX;
  double weight = 1.0;      // metres of point motion per unit of the signal
  double lo = 0, hi = 0;    // sample range
  double fallback = 0;      // DefaultSignalValue
  std::vector<double> samples;
  std::vector<double> coefficients;  // forward transform of the samples
};

struct Prepared {
  const Clip* clip = nullptr;
  double source_unit_in_metres = 1.0;
  ClipCoding coding = ClipCoding::kResident;
  int levels = 0;
  std::vector<wclip::RotationSource> rotation_source;
  std::vector<PreparedSignal> signals;
  std::vector<double> joint_scale;  // error scale per joint
  SynthesisBasis basis;             // of (frame count, levels), for the closed-loop rounding
};

// Whether `clip` holds the quantised signals of the packed asset `packed`.
bool SameQuantisedSignals(const WaveletClip& clip, const std::string& packed) {
  WaveletClipFile reference;
  if (!reference.Assign({reinterpret_cast<const std::byte*>(packed.data()), packed.size()}, "packed clip").empty()) return false;
  const WaveletClip& r = reference.clip();
  if (r.animated_count() != clip.animated_count() || r.frame_count() != clip.frame_count()) return false;
  std::vector<std::int32_t> a(clip.frame_count()), b(clip.frame_count());
  for (std::size_t i = 0; i < clip.animated_count(); ++i) {
    clip.ReadQuantised(static_cast<int>(i), a.data());
    r.ReadQuantised(static_cast<int>(i), b.data());
    if (a != b || static_cast<float>(clip.CoefficientStep(static_cast<int>(i), 0)) != static_cast<float>(r.CoefficientStep(static_cast<int>(i), 0)))
      return false;
  }
  return true;
}

bool IsAngleOrScale(wclip::SignalKind k) { return k >= wclip::SignalKind::kEulerX; }

Prepared Prepare(const Clip& clip, const BakeSettings& settings) {
  const Skeleton& skeleton = *clip.skeleton;
  const int n = clip.frame_count, J = skeleton.joint_count();
  Prepared p;
  p.clip = &clip;
  p.source_unit_in_metres = settings.source_unit_in_metres;
  p.coding = settings.coding;
  p.levels = std::clamp(settings.levels, 0, std::min(wavelet::LevelCount(n), wclip::kMaxSegments - 1));
  p.basis = SynthesisBasis(n, p.levels);
  p.joint_scale.assign(J, 1.0);
  for (const auto& [name, scale] : settings.joint_error_scale) {
    const int j = skeleton.FindJoint(name);
    if (j < 0) throw Error("--joint-error: no joint named '" + name + "'");
    if (!(scale > 0) || !std::isfinite(scale)) throw Error("--joint-error: scale of '" + name + "' must be positive");
    // The scale applies to the joint and everything below it unless overridden
    // there (parents come before their children: one pass).
    std::vector<char> below(J, 0);
    for (int k = j; k < J; ++k) {
      below[k] = k == j || (skeleton.joints[k].parent >= j && below[skeleton.joints[k].parent]);
      if (below[k]) p.joint_scale[k] = scale;
    }
  }
  const double shell = settings.shell_cm / 100.0;
  // reach[j]: max over points below j of (chain length from j + shell) / scale of the point's joint.
  // Computed bottom-up in one pass: per joint, for each distinct scale, the
  // longest chain + shell below it (a few scales: 1 and the --joint-error ones).
  std::vector<double> scales(p.joint_scale);
  std::sort(scales.begin(), scales.end());
  scales.erase(std::unique(scales.begin(), scales.end()), scales.end());
  const std::size_t S = scales.size();
  auto scale_index = [&](int joint) {
    return static_cast<std::size_t>(std::lower_bound(scales.begin(), scales.end(), p.joint_scale[joint]) - scales.begin());
  };
  constexpr double kNone = -1e300;
  std::vector<double> longest(static_cast<std::size_t>(J) * S, kNone);
  for (int j = 0; j < J; ++j) {
    const double per_joint_shell = settings.per_joint_shell_cm.empty() ? shell : settings.per_joint_shell_cm[j] / 100.0;
    longest[j * S + scale_index(j)] = per_joint_shell;
  }
  for (const EndSite& e : skeleton.end_sites) {
    double& l = longest[e.parent * S + scale_index(e.parent)];
    l = std::max(l, glm::length(glm::dvec3(e.offset)));
  }
  std::vector<double> reach(J, 0.0);
  for (int j = J - 1; j >= 0; --j) {
    for (std::size_t k = 0; k < S; ++k)
      if (longest[j * S + k] > kNone) reach[j] = std::max(reach[j], longest[j * S + k] / scales[k]);
    const int parent = skeleton.joints[j].parent;
    if (parent < 0) continue;
    const double bone = glm::length(glm::dvec3(skeleton.joints[j].rest.translation));
    for (std::size_t k = 0; k < S; ++k)
      if (longest[j * S + k] > kNone) longest[parent * S + k] = std::max(longest[parent * S + k], longest[j * S + k] + bone);
  }
  // A translation moves every point below by the same amount.
  std::vector<double> finest_scale(J, 1e300);
  for (int j = J - 1; j >= 0; --j) {
    finest_scale[j] = std::min(finest_scale[j], p.joint_scale[j]);
    const int parent = skeleton.joints[j].parent;
    if (parent >= 0) finest_scale[parent] = std::min(finest_scale[parent], finest_scale[j]);
  }

  std::vector<std::uint8_t> as_rotation_vector;
  if (settings.rotation_signals == RotationSignals::kRotationVector) as_rotation_vector.assign(J, 1);
  ClipSignals signals = ExtractSignals(clip, as_rotation_vector);
  p.rotation_source = signals.rotation_source;
  std::vector<double> scratch(n);
  for (ClipSignal& s : signals.signals) {
    PreparedSignal ps;
    ps.joint = s.joint;
    ps.kind = s.kind;
    ps.weight = IsAngleOrScale(s.kind) ? std::max(reach[s.joint], 1e-4) : 1.0 / finest_scale[s.joint];
    const auto [lo, hi] = std::minmax_element(s.values.begin(), s.values.end());
    ps.lo = *lo;
    ps.hi = *hi;
    ps.fallback = DefaultSignalValue(skeleton, s.joint, s.kind);
    ps.samples = std::move(s.values);
    ps.coefficients = ps.samples;
    wavelet::Forward<double>(ps.coefficients, scratch, p.levels);
    p.signals.push_back(std::move(ps));
  }
  // A joint whose three rotation-vector signals all collapse to the rest
  // rotation is handled in Quantise (the joint then uses its rest rotation).
  return p;
}

// Steps keep 8 significant bits (a relative change below 2^-9, which the
// measured search absorbs): the compact form codes such a float in about two
// bytes instead of four.
double RoundToSignificantBits(double x, int bits) {
  int exponent;
  const double fraction = std::frexp(x, &exponent);
  return std::ldexp(std::round(std::ldexp(fraction, bits)), exponent - bits);
}

// A constant is rounded to the power-of-two grid just finer than an eighth
// of its tolerance (it moves by at most 1/16 of the tolerance), for the same
// reason: 0.0123456789 at a 0.1 mm tolerance lands on the grid 2^-17 and
// keeps at most 11 significant bits, not 24; the compact form codes it as a
// multiple of that grid (CodeGridFloat), told the grid's exponent.
// GridExponentOf: floor(log2(tolerance / 8)), or kNoGrid.
int GridExponentOf(double tolerance) {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) return WaveletClipContents::Signal::kNoGrid;
  return static_cast<int>(std::floor(std::log2(tolerance / 8.0)));
}
double RoundToGrid(double x, int grid_exponent) {
  if (grid_exponent == WaveletClipContents::Signal::kNoGrid) return x;
  const double grid = std::ldexp(1.0, grid_exponent);
  return std::round(x / grid) * grid + 0.0;  // + 0.0: no negative zero
}

// Quantises one transformed signal: q = round(c / (step * gain[segment])),
// then, without a dead zone, the closed-loop rounding of `samples` (the
// signal before the transform) on `basis`; with the smallest widths that
// hold it (the step doubles in the rare case a width would exceed the
// format's limit).
QuantisedSignal QuantiseCoefficients(const std::vector<double>& coefficients, const std::vector<double>& samples, const SynthesisBasis& basis,
                                     double step, const float* gain, int levels, double dead_zone_of_details) {
  const int n = static_cast<int>(coefficients.size());
  int begin[wclip::kMaxSegments + 1];
  wclip::SegmentBegins(n, levels, begin);
  QuantisedSignal q;
  for (;;) {
    q.step = static_cast<float>(RoundToSignificantBits(step, 8));
    q.q.resize(n);
    double segment_step[wclip::kMaxSegments];
    for (int seg = 0; seg <= levels; ++seg) {
      segment_step[seg] = static_cast<double>(q.step) * gain[seg];
      // Details may round with a dead zone: values within 0.5 + dead zone steps
      // of zero become zero (cheaper to code; the tolerance search absorbs the error).
      const double dead_zone = seg == 0 ? 0.0 : dead_zone_of_details;
      for (int k = begin[seg]; k < begin[seg + 1]; ++k) {
        const double x = coefficients[k] / segment_step[seg];
        const double v = std::copysign(std::floor(std::abs(x) + 0.5 - dead_zone), x);
        q.q[k] = static_cast<std::int32_t>(std::clamp(v, -1.0e9, 1.0e9));
      }
    }
    // The dead zone trades error for zeros on purpose (mean-error targets);
    // the closed loop would undo it.
    if (dead_zone_of_details == 0.0) RefineRounding(basis, samples, segment_step, q.q);
    bool fits = true;
    for (int seg = 0; seg <= levels; ++seg) {
      const int w = seg == 0 ? wclip::ApproximationWidth(q.q.data(), begin[1], &q.approximation_bias)
                             : wclip::DetailWidth(q.q.data() + begin[seg], begin[seg + 1] - begin[seg]);
      q.width[seg] = static_cast<std::uint8_t>(std::min(w, 255));
      fits = fits && w <= wclip::kMaxWidth;
    }
    if (fits) return q;
    step *= 2.0;
  }
}

// What the search varies: the global tolerance, per-signal step factors and per-segment gains.
struct Plan {
  double tau = 0;  // metres
  std::vector<double> factor;
  float gain[wclip::kMaxSegments] = {1, 1, 1, 1, 1, 1, 1, 1};
  double dead_zone = 0.0;  // of detail rounding (DeadZone)
};

// The last quantisation of each signal, with what it was made from: the
// search changes one signal's step per candidate, and a signal whose step,
// gains and dead zone did not change quantises to the same values (the
// closed-loop rounding is the bake's most expensive part).
struct QuantisationCache {
  struct Entry {
    bool valid = false;
    double step = 0, dead_zone = 0;
    float gain[wclip::kMaxSegments] = {};
    QuantisedSignal q;
  };
  std::vector<Entry> entries;  // per prepared signal
};

// The asset contents of a plan.
WaveletClipContents Quantise(const Prepared& p, const Plan& plan, bool embed_skeleton, QuantisationCache& cache) {
  const double tau = plan.tau;
  const std::vector<double>& factor = plan.factor;
  const Clip& clip = *p.clip;
  const int n = clip.frame_count, L = p.levels;
  WaveletClipContents c;
  c.skeleton = clip.skeleton.get();
  c.embed_skeleton = embed_skeleton;
  c.coding = p.coding;
  c.source_unit_in_metres = p.source_unit_in_metres;
  c.frame_count = n;
  c.sample_rate = static_cast<float>(clip.sample_rate);
  c.levels = L;
  c.rotation_source = p.rotation_source;
  for (int seg = 0; seg < wclip::kMaxSegments; ++seg) c.segment_gain[seg] = plan.gain[seg];

  // First decide constant / dropped per signal.
  struct Choice { bool animated; bool dropped; float constant; int grid; };
  std::vector<Choice> choice(p.signals.size());
  for (std::size_t i = 0; i < p.signals.size(); ++i) {
    const PreparedSignal& s = p.signals[i];
    const double half = 0.5 * tau * factor[i] / s.weight;
    const double mid = 0.5 * (s.lo + s.hi);
    choice[i].animated = 0.5 * (s.hi - s.lo) > half;
    choice[i].grid = GridExponentOf(half);
    choice[i].constant = static_cast<float>(RoundToGrid(mid, choice[i].grid));
    choice[i].dropped = !choice[i].animated && std::abs(mid - s.fallback) <= half;
  }
  // Rotation vectors go all three or none (a joint either uses them or its rest rotation).
  for (std::size_t i = 0; i < p.signals.size(); ++i) {
    if (p.signals[i].kind != wclip::SignalKind::kRotationVectorX) continue;
    const bool all = choice[i].dropped && choice[i + 1].dropped && choice[i + 2].dropped;
    for (int a = 0; a < 3; ++a) choice[i + a].dropped = all;
    if (all) c.rotation_source[p.signals[i].joint] = wclip::RotationSource::kRest;
  }

  for (std::size_t i = 0; i < p.signals.size(); ++i) {
    const PreparedSignal& s = p.signals[i];
    if (choice[i].dropped) continue;
    WaveletClipContents::Signal out;
    out.joint = s.joint;
    out.kind = s.kind;
    out.animated = choice[i].animated;
    out.constant = choice[i].constant;
    out.constant_grid = choice[i].grid;
    if (out.animated) {
      const double step = tau * factor[i] / s.weight;
      out.animated_index = static_cast<int>(c.animated.size());
      cache.entries.resize(p.signals.size());
      QuantisationCache::Entry& e = cache.entries[i];
      if (!e.valid || e.step != step || e.dead_zone != plan.dead_zone || std::memcmp(e.gain, plan.gain, sizeof e.gain) != 0) {
        e.q = QuantiseCoefficients(s.coefficients, s.samples, p.basis, step, plan.gain, L, plan.dead_zone);
        e.valid = true, e.step = step, e.dead_zone = plan.dead_zone;
        std::memcpy(e.gain, plan.gain, sizeof e.gain);
      }
      c.animated.push_back(e.q);
    }
    c.signals.push_back(out);
  }
  return c;
}

struct Evaluation {
  std::string bytes;   // the asset (a resident search keeps only its size: Finish writes the kept one)
  std::size_t size = 0;
  std::string packed;  // the packed form of a compact or resident asset, which the error was measured on
  ErrorReport error;
  double score = 0;  // the target's measure (cm or ratio)
  bool met = false;
};

// Dead zone of detail rounding: it pays for mean-error targets (e_p, more
// zeros) and costs for max-error targets (measured on the ACL and CMU clips).
// 0.5 rounds details toward zero (q = trunc(c / step)): on the 41 AMC clips at
// e_p 0.5 cm the mean ratio is 82.7 at 0.3, 86.1 at 0.45, 87.0 at 0.5; above
// 0.5 the search collapses (3x larger assets at 0.55).
double DeadZone(BakeTarget target) { return target == BakeTarget::kPositionalDistortion ? 0.5 : 0.0; }

bool HasFullEulerJoint(const Skeleton& skeleton) {
  for (int j = 0; j < skeleton.joint_count(); ++j)
    if (HasFullEulerRotation(skeleton, j)) return true;
  return false;
}

// What the searches of one bake share, whatever their level count.
struct SearchInputs {
  const Clip* clip = nullptr;
  const BakeSettings* settings = nullptr;
  const ErrorMeasurer* measurer = nullptr;
  double raw = 0;  // RawClipBytes
  // The original's joint positions (the correction signals of every candidate need them).
  std::vector<glm::dvec3> original_positions;
};

// The search for the smallest asset that meets the target at one level
// count (docs/compression.md#search), in steps the caller runs in order:
// FindTolerance (1: the global tolerance), TuneGains (2: per-segment gains),
// then CoarsenSignals passes (3: per-signal step factors, one multiplier per
// pass). size() is the smallest asset that met the target so far (met()),
// Finish() returns it.
class TargetSearch {
 public:
  TargetSearch(const SearchInputs& in, int levels) : in_(in), settings_(*in.settings) {
    BakeSettings at = settings_;
    at.levels = levels;
    p_ = Prepare(*in.clip, at);
    plan_.factor.assign(p_.signals.size(), 1.0);
    plan_.dead_zone = DeadZone(settings_.target);
  }

  // Steps 2 and 3 apply (a target met, an optimised selection, an error target).
  bool optimising() const {
    return have_best_ && settings_.selection == Selection::kOptimized && settings_.target != BakeTarget::kRatio;
  }
  bool met() const { return have_best_; }
  std::size_t size() const { return best_.size; }
  int evaluations() const { return result_.evaluations; }

  // 1. Global tolerance: bracket, then bisect in log space. Larger tau = smaller file.
  void FindTolerance() {
    double good = 0, bad = 0;
    double tau = settings_.target == BakeTarget::kRatio ? 0.001 : settings_.value / 100.0;
    if (settings_.fixed_tolerance_cm > 0) {
      plan_.tau = settings_.fixed_tolerance_cm / 100.0;
      best_ = Evaluate(plan_);
      have_best_ = false;  // no search, no optimisation; report what the tolerance gives
      result_.tolerance_cm = settings_.fixed_tolerance_cm;
      return;
    }
    // Error targets are met for small tau (the largest such tau is smallest);
    // ratio targets for large tau (the smallest such tau is the most precise).
    const bool ratio = settings_.target == BakeTarget::kRatio;
    const double away = ratio ? 0.5 : 2.0;  // the step from a met tau towards the unmet side
    if (Consider(WithTau(tau))) {
      good = tau;
      for (int k = 0; k < 40; ++k) {
        tau *= away;
        if (!Consider(WithTau(tau))) { bad = tau; break; }
        good = tau;
      }
    } else {
      bad = tau;
      for (int k = 0; k < 40; ++k) {
        tau /= away;
        if (Consider(WithTau(tau))) { good = tau; break; }
        bad = tau;
      }
    }
    if (good > 0 && bad > 0) {
      for (int k = 0; k < 10; ++k) {
        const double mid = std::sqrt(good * bad);
        if (Consider(WithTau(mid))) good = mid;
        else bad = mid;
      }
    }
    plan_.tau = good > 0 ? good : tau;
    if (!have_best_) {  // the target cannot be met (e.g. a ratio beyond reach): the finest result, flagged
      best_ = Evaluate(plan_);
      result_.tolerance_cm = plan_.tau * 100.0;
    }
  }

  // 2. Per-segment gains: coarser or finer steps per level, kept when the
  //    target holds with fewer bytes (one pass, coarsest segment first).
  void TuneGains() {
    if (!optimising()) return;
    for (int seg = 0; seg <= p_.levels; ++seg) {
      for (const float g : {2.0f, 1.41421356f, 0.70710678f}) {
        Plan trial = plan_;
        trial.gain[seg] *= g;
        if (Consider(trial)) {
          plan_ = trial;
          break;
        }
      }
    }
  }

  // 3. One pass of per-signal coarsening by `multiplier`, largest
  //    contribution first, each kept while the target holds with fewer bytes.
  void CoarsenSignals(double multiplier) {
    if (!optimising()) return;
    if (order_.empty()) {
      for (std::size_t i = 0; i < p_.signals.size(); ++i)
        if (0.5 * (p_.signals[i].hi - p_.signals[i].lo) > 0.5 * plan_.tau / p_.signals[i].weight) order_.push_back(static_cast<int>(i));
      // Ties keep the index order, so the result is deterministic.
      std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) {
        return (p_.signals[a].hi - p_.signals[a].lo) * p_.signals[a].weight > (p_.signals[b].hi - p_.signals[b].lo) * p_.signals[b].weight;
      });
      // From here candidates differ from the plan in one signal: they are
      // measured against the plan's decode (only the joints whose channels
      // changed, and below them, are recomputed; the same report).
      kept_ = &plan_decode_;
      (void)Evaluate(plan_);  // keeps the plan's decode
    }
    for (const int i : order_) {
      Plan trial = plan_;
      trial.factor[i] *= multiplier;
      if (Consider(trial)) {
        plan_ = std::move(trial);
        plan_decode_.Accept();
      }
    }
  }

  // The result: the kept asset, checked to load and to expand to what its
  // error was measured on, with its report.
  BakeResult Finish() {
    const Clip& clip = *in_.clip;
    const std::vector<int> measured_feet = settings_.foot_joints.empty() ? DetectFeet(*clip.skeleton) : settings_.foot_joints;
    if (p_.coding == ClipCoding::kResident) best_.bytes = ResidentFromPacked(best_.packed);
    result_.foot_contact = MeasureFootContact(clip, Decode(best_.bytes), measured_feet);
    result_.bytes = std::move(best_.bytes);
    result_.error = std::move(best_.error);
    result_.target_met = best_.met;
    WaveletClipFile file;
    if (std::string why = file.Assign({reinterpret_cast<const std::byte*>(result_.bytes.data()), result_.bytes.size()}, "baked clip",
                                      WaveletClipFile::Expansion::kPacked);
        !why.empty())
      throw Error("internal: the baked clip does not load: " + why);
    if (p_.coding == ClipCoding::kRange &&
        (file.clip().size_bytes() != best_.packed.size() || std::memcmp(&file.clip().header(), best_.packed.data(), best_.packed.size()) != 0))
      throw Error("internal: the compact clip does not expand to the packed form its error was measured on");
    if (p_.coding == ClipCoding::kResident && !SameQuantisedSignals(file.clip(), best_.packed))
      throw Error("internal: the resident clip does not hold the integers of the packed form its error was measured on");
    // What an engine holds: the file as it is, or a compact file expanded as WaveletClipFile does.
    WaveletClipFile loaded;
    (void)loaded.Assign({reinterpret_cast<const std::byte*>(result_.bytes.data()), result_.bytes.size()}, "baked clip");
    result_.runtime_bytes = loaded.clip().size_bytes();
    for (int lod = 0; lod <= loaded.clip().detail_levels(); ++lod) {
      BakeResult::LevelOfDetail level;
      level.bytes = LevelOfDetailBytes(loaded.clip(), lod);
      if (lod == 0) {
        level.ep_cm = result_.error.positional_distortion_cm, level.max_vv_error_cm = result_.error.max_virtual_vertex_error_cm;
      } else {
        Clip coarse = DecodeWaveletClip(loaded.clip(), in_.clip->skeleton, nullptr, lod);
        ApplyFootCorrection(loaded.clip(), &coarse);
        const ErrorReport e = in_.measurer->Measure(coarse);
        level.ep_cm = e.positional_distortion_cm, level.max_vv_error_cm = e.max_virtual_vertex_error_cm;
      }
      result_.levels_of_detail.push_back(level);
    }
    for (const wclip::SignalEntry& s : file.clip().signals()) ++((s.flags & wclip::kAnimated) ? result_.animated_signals : result_.constant_signals);
    result_.levels = file.clip().levels();
    for (int j = 0; j < file.clip().joint_count(); ++j)
      result_.rotation_vector_joints += HasFullEulerRotation(*clip.skeleton, j) &&
                                        file.clip().joints()[j].rotation_source == static_cast<std::uint8_t>(wclip::RotationSource::kRotationVector);
    result_.dropped_signals = static_cast<int>(p_.signals.size()) - result_.animated_signals - result_.constant_signals;
    return std::move(result_);
  }

 private:
  Plan WithTau(double tau) const {
    Plan q = plan_;
    q.tau = tau;
    return q;
  }

  static void Load(const std::string& bytes, WaveletClipFile* file) {
    if (std::string why = file->Assign({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}, "baked clip"); !why.empty())
      throw Error("internal: the baked clip does not load: " + why);
  }

  Clip Decode(const WaveletClip& clip) {
    Clip decoded = DecodeWaveletClip(clip, in_.clip->skeleton, &decode_cache_);
    ApplyFootCorrection(clip, &decoded);
    return decoded;
  }

  Clip Decode(const std::string& bytes) {
    WaveletClipFile file;
    Load(bytes, &file);
    return Decode(file.clip());
  }

  // Encodes, decodes and measures a plan. The foot-correction signals of a
  // plan are computed from its own decoded clip (closed loop), then quantised
  // with their own tolerance.
  Evaluation Evaluate(const Plan& plan) {
    const Clip& clip = *in_.clip;
    const std::vector<int>& feet = settings_.foot_joints;
    ++result_.evaluations;
    Evaluation e;
    WaveletClipContents contents = Quantise(p_, plan, settings_.embed_skeleton, quantised_);
    contents.annotation_section = settings_.annotation_section;
    if (!feet.empty()) {
      // The decode is the same from either form; the packed one is quicker
      // to write and leaves the chooser to the asset's own signals.
      contents.coding = ClipCoding::kPacked;
      const Clip uncorrected = Decode(WriteWaveletClip(contents));
      contents.coding = p_.coding;
      const std::vector<std::vector<double>> d = FootCorrectionSignals(in_.original_positions, uncorrected, feet);
      const double foot_tau = settings_.foot_error_cm > 0 ? settings_.foot_error_cm / 100.0 : plan.tau;
      std::vector<double> scratch(clip.frame_count);
      for (std::size_t f = 0; f < feet.size(); ++f) {
        contents.feet.push_back({feet[f], static_cast<int>(contents.animated.size())});
        for (int a = 0; a < 3; ++a) {
          std::vector<double> coefficients = d[3 * f + a];
          wavelet::Forward<double>(coefficients, scratch, p_.levels);
          contents.animated.push_back(QuantiseCoefficients(coefficients, d[3 * f + a], p_.basis, foot_tau, plan.gain, p_.levels, plan.dead_zone));
        }
      }
    }
    // The error is measured on the packed form, to which the compact file
    // expands byte for byte and which holds the resident form's integers
    // (both checked for the kept asset at the end): the same decode.
    if (contents.coding == ClipCoding::kResident) {
      contents.coding = ClipCoding::kPacked;
      e.packed = WriteWaveletClip(contents);
    } else {
      e.bytes = WriteWaveletClip(contents, &writer_cache_);
      e.size = e.bytes.size();
      if (contents.coding == ClipCoding::kRange) {
        contents.coding = ClipCoding::kPacked;
        e.packed = WriteWaveletClip(contents);
      }
    }
    WaveletClipFile measured;
    Load(e.packed.empty() ? e.bytes : e.packed, &measured);
    if (p_.coding == ClipCoding::kResident) {
      // The search ranks candidates by the resident size without residual
      // predictions (choosing them costs more than the rest of a candidate);
      // the kept asset gets them in Finish.
      ResidentClipBuilder builder;
      ResidentClipBuilder::Options options;
      options.predict_residuals = false;
      if (std::string why = builder.Prepare(measured.clip(), options); !why.empty()) throw Error("cannot bake: " + why);
      e.size = builder.size();
    }
    const Clip decoded = Decode(measured.clip());
    e.error = kept_ ? in_.measurer->Measure(decoded, kept_) : in_.measurer->Measure(decoded);
    switch (settings_.target) {
      case BakeTarget::kMaxVirtualVertexError: {
        double worst = 0;
        for (std::size_t j = 0; j < e.error.per_joint_max_virtual_vertex_error_cm.size(); ++j)
          worst = std::max(worst, e.error.per_joint_max_virtual_vertex_error_cm[j] / p_.joint_scale[j]);
        e.score = worst;
        e.met = worst <= settings_.value;
        break;
      }
      case BakeTarget::kPositionalDistortion:
        e.score = e.error.positional_distortion_cm;
        e.met = e.score <= settings_.value;
        break;
      case BakeTarget::kRatio:
        e.score = in_.raw / static_cast<double>(e.size);
        e.met = e.score >= settings_.value;
        break;
    }
    return e;
  }

  // Keeps the smallest asset that meets the target; true when `candidate` meets it.
  bool Consider(const Plan& candidate) {
    Evaluation e = Evaluate(candidate);
    const bool met = e.met;
    // Error targets: the smallest asset that meets them; ratio targets: the most precise one that does.
    const bool better = !have_best_ || (settings_.target == BakeTarget::kRatio ? candidate.tau < result_.tolerance_cm / 100.0
                                                                                : e.size < best_.size);
    if (met && better) {
      best_ = std::move(e);
      have_best_ = true;
      result_.tolerance_cm = candidate.tau * 100.0;
    }
    return met;
  }

  const SearchInputs& in_;
  const BakeSettings& settings_;
  Prepared p_;
  Plan plan_;
  Evaluation best_;
  bool have_best_ = false;
  BakeResult result_;
  std::vector<int> order_;             // step 3's signal order, once step 3 starts
  ErrorMeasurer::Kept plan_decode_;    // the plan's decode, during step 3
  ErrorMeasurer::Kept* kept_ = nullptr;
  DecodeCache decode_cache_;           // the search decodes one similar clip after another
  CompactWriterCache writer_cache_;    // kept across the search's candidate assets
  QuantisationCache quantised_;
};

// Step 3's multipliers, one pass each.
constexpr double kCoarsening[] = {4.0, 2.0, 1.41421356, 1.18920712};
// --effort fast's one pass.
constexpr double kFastCoarsening = 2.0;

}  // namespace

int DefaultLevels(BakeTarget target) {
  return target == BakeTarget::kMaxVirtualVertexError ? kLevelsRace : 3;
}

BakeResult BakeWaveletClip(const Clip& clip, const BakeSettings& settings) {
  if (settings.coding == ClipCoding::kResident && settings.levels != 0) {
    if (settings.levels > 0) throw Error("cannot bake: the resident form has no wavelet levels (give --levels 0, or --coding range or packed)");
    BakeSettings resolved = settings;
    resolved.levels = 0;
    return BakeWaveletClip(clip, resolved);
  }
  if (settings.levels == kLevelsDefault) {
    BakeSettings resolved = settings;
    resolved.levels = DefaultLevels(settings.target);
    return BakeWaveletClip(clip, resolved);
  }
  const auto start = std::chrono::steady_clock::now();
  // The "auto" settings bake every alternative and keep the smallest asset
  // that meets the target (the first of equals). Predicting the winner was
  // tried and failed for the rotation form: per joint at the tolerance of a
  // first bake, and per clip from two standard-selection bakes, each picked
  // the larger asset on half of the CMU clips tried (docs/compression.md#signals).
  auto smallest = [&](const std::vector<BakeSettings>& alternatives) {
    BakeResult best;
    int evaluations = 0;
    for (std::size_t a = 0; a < alternatives.size(); ++a) {
      BakeResult r = BakeWaveletClip(clip, alternatives[a]);
      evaluations += r.evaluations;
      if (a == 0 || (r.target_met && !best.target_met) || (r.target_met == best.target_met && r.bytes.size() < best.bytes.size())) best = std::move(r);
    }
    best.evaluations = evaluations;
    best.bake_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return best;
  };
  if (settings.levels == kLevelsAuto && clip.frame_count > 0) {
    std::vector<BakeSettings> alternatives;
    for (int levels = 0; levels <= std::min(4, wavelet::LevelCount(clip.frame_count)); ++levels) {
      alternatives.push_back(settings);
      alternatives.back().levels = levels;
    }
    return smallest(alternatives);
  }
  if (settings.rotation_signals == RotationSignals::kAuto && clip.skeleton && HasFullEulerJoint(*clip.skeleton) && clip.frame_count > 0) {
    BakeSettings euler = settings, vector = settings;
    euler.rotation_signals = RotationSignals::kSource;
    vector.rotation_signals = RotationSignals::kRotationVector;
    return smallest({euler, vector});
  }
  if (std::string e = clip.Validate(); !e.empty()) throw Error("cannot bake: " + e);
  if (clip.frame_count < 1) throw Error("cannot bake: the clip has no frames");
  if (clip.skeleton->joint_count() > 0xFFFF || clip.skeleton->channel_count() > 0xFFFF) throw Error("cannot bake: more than 65535 joints or channels");
  if (!(settings.value > 0) || !std::isfinite(settings.value)) throw Error("cannot bake: the target must be a positive number");
  if (!settings.per_joint_shell_cm.empty() && settings.per_joint_shell_cm.size() != static_cast<std::size_t>(clip.skeleton->joint_count()))
    throw Error("cannot bake: per-joint shell distances do not match the joint count");
  for (const int f : settings.foot_joints) {
    if (f < 0 || f >= clip.skeleton->joint_count()) throw Error("cannot bake: foot joint index out of range");
    if (std::string why = CheckFootChain(*clip.skeleton, f); !why.empty()) throw Error("cannot bake: " + why);
  }

  ErrorMetricsOptions metric_options;
  metric_options.shell_distance_cm = settings.shell_cm;
  metric_options.per_joint_shell_cm = settings.per_joint_shell_cm;
  const ErrorMeasurer measurer(clip, metric_options);
  SearchInputs in;
  in.clip = &clip;
  in.settings = &settings;
  in.measurer = &measurer;
  in.raw = RawClipBytes(clip);
  if (!settings.foot_joints.empty()) in.original_positions = ComputeClipJointPositions(clip);

  // The level race (docs/compression.md#levels): every level count from 0 to
  // kRaceLevels runs steps 1-2 and the first coarsening pass; those within
  // kRaceMargin of the smallest run the second pass; the smallest then
  // finishes alone.
  std::vector<int> levels;
  // (A ratio target is met by every level count; its best asset is the most
  // precise, which sizes do not rank: it keeps 3 levels.)
  if (settings.levels == kLevelsRace && settings.target == BakeTarget::kRatio) {
    levels.push_back(3);
  } else if (settings.levels == kLevelsRace) {
    for (int l = 0; l <= std::min({kRaceLevels, wavelet::LevelCount(clip.frame_count), wclip::kMaxSegments - 1}); ++l) levels.push_back(l);
  } else {
    levels.push_back(settings.levels);
  }
  std::vector<std::unique_ptr<TargetSearch>> searches;
  for (const int l : levels) {
    searches.push_back(std::make_unique<TargetSearch>(in, l));
    searches.back()->FindTolerance();
    searches.back()->TuneGains();
  }
  // The smallest of the searches that met the target (the first of equals;
  // the first search when none did).
  auto smallest_search = [&] {
    std::size_t best = 0;
    for (std::size_t i = 1; i < searches.size(); ++i)
      if (searches[i]->met() && (!searches[best]->met() || searches[i]->size() < searches[best]->size())) best = i;
    return best;
  };
  int dropped_evaluations = 0;
  std::size_t pass = 0;
  for (; pass < 2 && searches.size() > 1; ++pass) {
    for (auto& s : searches) s->CoarsenSignals(kCoarsening[pass]);
    const std::size_t best = smallest_search();
    const double limit = pass == 0 ? kRaceMargin * static_cast<double>(searches[best]->size()) : 0.0;
    std::vector<std::unique_ptr<TargetSearch>> kept;
    for (std::size_t i = 0; i < searches.size(); ++i) {
      if (i == best || (searches[i]->met() && static_cast<double>(searches[i]->size()) <= limit)) kept.push_back(std::move(searches[i]));
      else dropped_evaluations += searches[i]->evaluations();
    }
    searches = std::move(kept);
  }
  TargetSearch& winner = *searches[smallest_search()];
  if (settings.effort == Effort::kFast) {
    if (pass == 0) winner.CoarsenSignals(kFastCoarsening);
  } else {
    for (; pass < std::size(kCoarsening); ++pass) winner.CoarsenSignals(kCoarsening[pass]);
  }
  BakeResult result = winner.Finish();
  result.evaluations += dropped_evaluations;
  result.bake_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace wavanim
