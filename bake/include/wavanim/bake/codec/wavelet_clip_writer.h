// Serialises quantised signals into a .wclip (docs/format.md#wclip). The
// encoder (wavelet_clip_encoder.h) decides what to store; this writes it,
// byte for byte as the format says, deterministically.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wavanim/bake/codec/coefficient_prediction.h"
#include "wavanim/bake/codec/range_encoder.h"
#include "wavanim/runtime/coefficient_coding.h"
#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/wavelet_clip_format.h"

namespace wavanim {

struct QuantisedSignal {
  float step = 1.0f;                // of segment s: step * segment_gain[s]
  std::int32_t approximation_bias = 0;
  std::uint8_t width[wclip::kMaxSegments] = {};
  std::vector<std::int32_t> q;      // n quantised coefficients, layout [s_L | d_L | ... | d_1]
};

// The forms of a .wclip (docs/format.md).
enum class ClipCoding {
  kPacked,    // coefficient planes, sampled in place (the benchmark baseline)
  kRange,     // the compact, range-coded file: smallest on disk, expanded on load
  kResident,  // keys and residual blocks, sampled in place (0 wavelet levels)
};

struct WaveletClipContents {
  const Skeleton* skeleton = nullptr;
  bool embed_skeleton = true;
  ClipCoding coding = ClipCoding::kPacked;
  double source_unit_in_metres = 1.0;  // recorded in the skeleton section, for exports
  int frame_count = 0;
  float sample_rate = 30.0f;
  int levels = 0;
  float segment_gain[wclip::kMaxSegments] = {1, 1, 1, 1, 1, 1, 1, 1};
  std::vector<wclip::RotationSource> rotation_source;  // per joint
  struct Signal {
    int joint = 0;
    wclip::SignalKind kind = wclip::SignalKind::kTranslationX;
    bool animated = false;
    float constant = 0.0f;
    // The power-of-two grid the constant was rounded to (its exponent), so
    // that the compact form codes it as a multiple of that; kNoGrid: any float.
    static constexpr int kNoGrid = kNoGridHint;
    int constant_grid = kNoGrid;
    int animated_index = 0;
  };
  std::vector<Signal> signals;         // sorted by joint, then kind
  std::vector<QuantisedSignal> animated;
  struct Foot {
    int joint = 0;
    int first_animated = 0;  // 3 entries of `animated`
  };
  std::vector<Foot> feet;
  // Events, sync markers and root motion, as WriteAnnotationSection
  // (clip_annotation_writer.h) lays them out; empty: none.
  std::string annotation_section;
};

// What a search that writes many similar compact assets keeps from one to
// the next, so that only what changed is measured and coded again (the bytes
// are the same either way): the prediction chooser, and each coefficient
// block's stream with the versions of the signals it was coded from and the
// coder's state and models before each of them — a block whose first changed
// signal is i is coded again from i on.
struct CompactWriterCache {
  PredictionChooser predictions;
  struct Block {
    std::vector<std::uint64_t> versions;
    std::string stream;
    std::vector<rc::RangeEncoder::State> state_before;
    std::vector<CoefficientModels> models_before;
  };
  std::vector<Block> blocks;
};

// The asset bytes. Throws wavanim::Error when a width exceeds the format's
// limit, or when the resident form is asked for a clip with wavelet levels.
std::string WriteWaveletClip(const WaveletClipContents& contents, CompactWriterCache* cache = nullptr);

// The resident form of packed asset bytes (resident_clip_builder.h). Throws
// wavanim::Error when they do not load or have wavelet levels.
std::string ResidentFromPacked(const std::string& packed);

// The skeleton section alone (docs/format.md#skeleton-section).
std::string WriteSkeletonSection(const Skeleton& skeleton, double source_unit_in_metres);

}  // namespace wavanim
