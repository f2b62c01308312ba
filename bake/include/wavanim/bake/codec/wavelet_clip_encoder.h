// Bakes a clip into a .wclip (docs/compression.md): signals, cubic lifting
// wavelets over `levels` levels, error-driven quantisation, a search of the
// global tolerance for the requested target, then (optimized selection) a
// per-signal greedy coarsening that keeps the target.
//
// Quantisation. Signal i of joint j gets the step
//     step_i = tau * m_i / w_i,
// where tau is the global tolerance (metres), w_i how far a unit change of the
// signal moves the points it drives (1 for a translation; for an angle or a
// scale, the longest chain from the joint to a point below it plus the shell
// distance, each point's distance divided by its joint's error scale), and m_i
// >= 1 the per-signal factor the optimized pass finds. A signal whose samples
// all lie within tau / (2 w_i) of one value is stored as that constant, and
// left out when the constant is its default.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "wavanim/bake/codec/foot_correction.h"
#include "wavanim/bake/codec/wavelet_clip_writer.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/runtime/clip.h"

namespace wavanim {

enum class BakeTarget {
  kMaxVirtualVertexError,  // --max-error CM (the shell distance from `shell_cm`)
  kPositionalDistortion,   // --ep CM
  kRatio,                  // --ratio R (raw = frames x channels x 4 bytes)
};

enum class Selection {
  kStandard,   // one global tolerance
  kOptimized,  // then per-signal coarsening while the target holds
};

// How long the optimized selection searches (docs/compression.md#bake-time).
enum class Effort {
  kDefault,  // four coarsening passes (x4, x2, x1.41, x1.19)
  kFast,     // one pass (x2): about a tenth of the evaluations
};

// How joints with Euler channels are coded (docs/compression.md#signals).
enum class RotationSignals {
  kSource,          // as their Euler angles
  kRotationVector,  // as rotation vectors of the whole local rotation
  kAuto,            // both, keeping the smaller asset (twice the bake time)
};

// BakeSettings::levels: a level count in [0, 7], or one of these.
inline constexpr int kLevelsAuto = -1;     // bake fully at 0..4 levels and keep the smallest asset
inline constexpr int kLevelsDefault = -2;  // DefaultLevels(target)
inline constexpr int kLevelsRace = -3;     // the level race below

// The level race: searches at 0 .. kRaceLevels levels run side by side through
// the global tolerance, the segment gains and the first coarsening pass; those
// within kRaceMargin of the smallest run the second pass; the smallest of
// those finishes alone (docs/compression.md#levels). The best level count
// depends on the clip, not only on its rate (at the ACL clips' 0.01-0.05 cm,
// 24 Hz: 0 levels on all 17; CMU at 120 Hz: 1 or 2, up to 15 % apart), and
// the ranking after two passes was the final one on every clip measured,
// where the ranking of the global tolerance alone was not (it favours 0).
// Error targets only: with a ratio target the race is 3 levels.
inline constexpr int kRaceLevels = 3;
inline constexpr double kRaceMargin = 1.03;

// The level count a bake uses when none is given: the race for max-error
// targets (game precision, where almost every coefficient is kept and the
// best depth varies); 3 levels for mean-error and ratio targets (coarse, most
// details dropped: their assets shrink with depth — e_p 0.5 cm: 1 level is
// 58 % larger than 3 — and one search keeps the bake within 1 ms per frame).
int DefaultLevels(BakeTarget target);

struct BakeSettings {
  BakeTarget target = BakeTarget::kMaxVirtualVertexError;
  double value = 0.01;  // cm, or the ratio
  Selection selection = Selection::kOptimized;
  Effort effort = Effort::kDefault;
  double shell_cm = 3.0;
  std::vector<double> per_joint_shell_cm;  // optional (ACL's vertex_distance)
  // Joint name -> multiplier of the error target for that joint and its
  // reach (0.5 = twice as precise, 4 = looser).
  std::vector<std::pair<std::string, double>> joint_error_scale;
  // > 0: skip the search and quantise at this tolerance (cm) — for tests and
  // tools that need one fixed quantisation, not a target.
  double fixed_tolerance_cm = 0.0;
  int levels = kLevelsDefault;  // clamped to [0, min(LevelCount(n), 7)], or kLevelsAuto / kLevelsDefault / kLevelsRace
  bool embed_skeleton = true;
  // The resident form (the default: sampled in place; 0 wavelet levels, so
  // any level setting but 0 is an error and the race is not run), the
  // range-coded file (smallest on disk, expanded on load) or the packed form.
  ClipCoding coding = ClipCoding::kResident;
  // Rotation vectors by default: smaller than Euler angles on most CMU clips
  // at every target measured (docs/compression.md#signals).
  RotationSignals rotation_signals = RotationSignals::kRotationVector;
  double source_unit_in_metres = 1.0;  // recorded for exports (BVH in the source's unit)
  // Foot correction (foot_correction.h): joints to correct; empty = none.
  std::vector<int> foot_joints;
  double foot_error_cm = 0.0;  // target max error of the foot correction signals (0 = the clip's target error / 2)
  // Stored in the asset as it is (events, sync markers, root motion:
  // WriteAnnotationSection in clip_annotation_writer.h); empty: none.
  std::string annotation_section;
};

struct BakeResult {
  std::string bytes;            // the asset
  std::size_t runtime_bytes = 0;  // its size once loaded (WaveletClipFile: a range-coded file is expanded)
  ErrorReport error;            // measured by decoding `bytes` (reference decoder, foot correction applied)
  double tolerance_cm = 0.0;    // the global tau found
  bool target_met = false;
  int evaluations = 0;          // encode + decode + measure rounds
  int animated_signals = 0, constant_signals = 0, dropped_signals = 0;
  int rotation_vector_joints = 0;  // Euler joints coded as rotation vectors
  int levels = 0;                  // wavelet levels of the asset
  double bake_ms = 0.0;
  // Footskate on the contact frames of the feet (the corrected ones, or the
  // detected ones when not correcting), measured on the decoded result.
  FootContactReport foot_contact;
  // Per level of detail of the loaded asset (SamplingJob::level_of_detail,
  // 0 first): its error and the bytes a sample at it reads.
  struct LevelOfDetail {
    double ep_cm = 0, max_vv_error_cm = 0;
    std::size_t bytes = 0;
  };
  std::vector<LevelOfDetail> levels_of_detail;
};

// Throws wavanim::Error on an invalid clip or settings.
BakeResult BakeWaveletClip(const Clip& clip, const BakeSettings& settings);

// The raw size the ratio is measured against: frames x channels x 4 bytes.
double RawClipBytes(const Clip& clip);

}  // namespace wavanim
