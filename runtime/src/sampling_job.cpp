#include "wavanim/runtime/sampling_job.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "prefetch.h"
#include "resident_decode.h"
#include "wavanim/runtime/signal_pose.h"
#include "wavanim/runtime/two_bone_ik.h"
#include "wavanim/runtime/wavelet_synthesis.h"

namespace wavanim {

namespace {

// Lanes per block of the tail-free accumulation (AccumulatePlane): two SSE
// vectors of 32-bit lanes, of 16- and 8-bit lanes after widening.
template <typename Lane>
constexpr int kLaneBlock = sizeof(Lane) == 4 ? 4 : 8;
constexpr int kMaxLaneBlock = 8;

// A resident cursor: base and delta per signal, and a block's interior residuals.
std::size_t ResidentCursorValues(const WaveletClip& clip) {
  return clip.animated_count() * (2 + static_cast<std::size_t>(clip.resident_layout().block_frames));
}

// The accumulators hold a plane's lanes rounded up to the largest block.
std::size_t AccumulatorLanes(const WaveletClip& clip) {
  return (static_cast<std::size_t>(clip.planes().max_plane_lanes) + kMaxLaneBlock - 1) / kMaxLaneBlock * kMaxLaneBlock;
}

}  // namespace

void SamplingContext::Reserve(const WaveletClip& clip) {
  if (clip.empty() || Fits(clip)) return;
  const std::size_t animated = std::max(values_[0].size(), static_cast<std::size_t>(clip.animated_count()));
  const std::size_t lanes = std::max(runs_.size(), static_cast<std::size_t>(clip.planes().lane_count));
  const std::size_t plane = std::max(accumulator_[0].size(), AccumulatorLanes(clip));
  for (int i = 0; i < 2; ++i) {
    values_[i].assign(animated, 0.0f);
    accumulator_[i].assign(plane, 0.0f);
  }
  selected_.assign(animated, 0);
  mask_.assign(std::max(mask_.size(), static_cast<std::size_t>(clip.joint_count())), 0);
  runs_.assign(lanes, Run{0, 0});  // a plane of m lanes has at most ceil(m / 2) runs
  if (clip.resident())
    block_values_.assign(std::max(block_values_.size(), ResidentCursorValues(clip)), 0);
  clip_id_ = 0;
  have_selection_ = false;
  Invalidate();
}

bool SamplingContext::Fits(const WaveletClip& clip) const {
  return values_[0].size() >= clip.animated_count() && mask_.size() >= static_cast<std::size_t>(clip.joint_count()) && runs_.size() >= clip.planes().lane_count &&
         accumulator_[0].size() >= AccumulatorLanes(clip) && (!clip.resident() || block_values_.size() >= ResidentCursorValues(clip));
}

void SamplingContext::Invalidate() {
  frame_ = -1;
  seek_frame_ = -2;
  have_next_ = false;
  block_ = -1;
  last_block_ = -2;
}

std::size_t SamplingContext::size_bytes() const {
  return sizeof(*this) + 2 * (values_[0].capacity() + accumulator_[0].capacity()) * sizeof(float) + selected_.capacity() + mask_.capacity() +
         runs_.capacity() * sizeof(Run) + block_values_.capacity() * sizeof(std::int32_t);
}

void ClipFrameAt(const WaveletClip& clip, float time, bool loop, int* frame, float* alpha) {
  const int n = clip.frame_count();
  if (n <= 1 || !std::isfinite(time)) {
    *frame = 0;
    *alpha = 0.0f;
    return;
  }
  const double rate = clip.sample_rate(), period = (n - 1) / rate;
  double t = time;
  if (loop) {
    t = std::fmod(t, period);
    if (t < 0) t += period;
  }
  const double u = std::clamp(t * rate, 0.0, static_cast<double>(n - 1));
  const int f = std::min(static_cast<int>(u), n - 1);
  *frame = f;
  *alpha = f >= n - 1 ? 0.0f : static_cast<float>(u - f);
}

namespace {

using detail::PrefetchRange;

bool Masked(std::span<const std::uint8_t> mask, int joint) { return !mask.empty() && mask[joint] == 0; }

// A foot is corrected only when it, its knee, its hip and every joint above are sampled.
bool FootChainSampled(const Skeleton& skeleton, std::span<const std::uint8_t> mask, int foot) {
  if (mask.empty()) return true;
  for (int j = foot; j >= 0; j = skeleton.joints[j].parent)
    if (mask[j] == 0) return false;
  return true;
}

// Row of a plane holding coefficient `index` (absolute, as in a synthesis
// row) of a segment that begins at `segment_begin`; `stride` elements per row.
template <typename Lane>
const Lane* PlaneRow(const Lane* data, std::size_t stride, std::uint32_t index, int segment_begin) {
  return data + static_cast<std::size_t>(static_cast<int>(index) - segment_begin) * stride;
}

// One pass of kTerms row terms over lanes [begin, end):
//   acc_f[j] (= when kFirst, else +=) sum_t w_f[t] src[t][j], in t order.
// The block path and the masked (run) path both sum this way, so a lane's
// value does not depend on the mask. kBlocks: [begin, end) is whole blocks.
template <typename Lane, int kFrames, int kTerms, bool kFirst, bool kBlocks>
void Pass(const Lane* const* rows, const float* weights0, const float* weights1, int begin, int end, float* __restrict acc0,
          float* __restrict acc1) {
  // Local copies: the accumulator stores could otherwise alias them.
  const Lane* src[kTerms];
  float w0[kTerms], w1[kTerms];
  for (int t = 0; t < kTerms; ++t) src[t] = rows[t], w0[t] = weights0[t], w1[t] = weights1[t];
  constexpr int B = kBlocks ? kLaneBlock<Lane> : 1;
  for (int jb = begin; jb < end; jb += B)
    for (int u = 0; u < B; ++u) {
      const int j = jb + u;
      float s0 = kFirst ? 0.0f : acc0[j], s1 = 0.0f;
      if constexpr (kFrames == 2) s1 = kFirst ? 0.0f : acc1[j];
      for (int t = 0; t < kTerms; ++t) {
        const float v = static_cast<float>(src[t][j]);
        s0 += w0[t] * v;
        if constexpr (kFrames == 2) s1 += w1[t] * v;
      }
      acc0[j] = s0;
      if constexpr (kFrames == 2) acc1[j] = s1;
    }
}

// The passes of one plane's row terms k_begin..k_end (up to four terms a
// pass: a segment has 1-9 terms, so most planes take one or two passes) over
// lanes [begin, end); with `first`, the first pass writes the accumulators.
template <typename Lane, int kFrames, bool kBlocks>
void Passes(const Lane* data, std::size_t stride, const wavelet::SynthesisPairRow& row, int k_begin, int k_end, int segment_begin, bool first,
            int begin, int end, float* acc0, float* acc1) {
  const Lane* src[4];
  for (int k = k_begin; k < k_end; k += 4) {
    const int n = std::min(4, k_end - k);
    for (int t = 0; t < n; ++t) src[t] = PlaneRow(data, stride, row.index[k + t], segment_begin);
    const float* w0 = row.weight[0] + k;
    const float* w1 = row.weight[1] + k;
    switch (n * 2 + (first && k == k_begin)) {
      case 2: Pass<Lane, kFrames, 1, false, kBlocks>(src, w0, w1, begin, end, acc0, acc1); break;
      case 3: Pass<Lane, kFrames, 1, true, kBlocks>(src, w0, w1, begin, end, acc0, acc1); break;
      case 4: Pass<Lane, kFrames, 2, false, kBlocks>(src, w0, w1, begin, end, acc0, acc1); break;
      case 5: Pass<Lane, kFrames, 2, true, kBlocks>(src, w0, w1, begin, end, acc0, acc1); break;
      case 6: Pass<Lane, kFrames, 3, false, kBlocks>(src, w0, w1, begin, end, acc0, acc1); break;
      case 7: Pass<Lane, kFrames, 3, true, kBlocks>(src, w0, w1, begin, end, acc0, acc1); break;
      case 8: Pass<Lane, kFrames, 4, false, kBlocks>(src, w0, w1, begin, end, acc0, acc1); break;
      default: Pass<Lane, kFrames, 4, true, kBlocks>(src, w0, w1, begin, end, acc0, acc1); break;
    }
  }
}

// AccumulatePlane over a whole plane in blocks of lanes, when the bytes
// after its last needed row stay inside the payload (`readable_end`); false
// (nothing done) otherwise. Planes are small (1-70 lanes), so a vectorised
// loop's scalar remainder cost as much as its vector body; here the pad lanes
// read the next row's (or plane's, or the payload padding's) bytes into
// accumulator lanes that are never scattered.
template <typename Lane, int kFrames>
bool AccumulatePlaneBlocks(const Lane* data, std::uint32_t lanes, const wavelet::SynthesisPairRow& row, int k_begin, int k_end, int segment_begin,
                           bool first, const std::uint8_t* readable_end, float* acc0, float* acc1) {
  constexpr int B = kLaneBlock<Lane>;
  const int padded = static_cast<int>((lanes + B - 1) / B * B);
  const std::size_t stride = lanes;
  // The rows of a segment's terms come in increasing order: check the last.
  // (As integers: a pointer past the buffer may not even be formed.)
  const auto last_row = reinterpret_cast<std::uintptr_t>(PlaneRow(data, stride, row.index[k_end - 1], segment_begin));
  if (last_row + sizeof(Lane) * static_cast<std::size_t>(padded) > reinterpret_cast<std::uintptr_t>(readable_end)) return false;
  Passes<Lane, kFrames, true>(data, stride, row, k_begin, k_end, segment_begin, first, 0, padded, acc0, acc1);
  return true;
}

// acc_f[j] (= when `first`, else +=) the sum over the row terms of segment s
// (at least one) of weight_f * lane j of the term's plane row, for the
// selected runs of lanes. The inner loop is a contiguous
// convert-multiply-add that compilers vectorise.
template <typename Lane, int kFrames>
void AccumulatePlane(const Lane* data, std::uint32_t lanes, const wavelet::SynthesisPairRow& row, int k_begin, int k_end, int segment_begin,
                     bool first, const SamplingContext::Run* runs, int run_count, const std::uint8_t* readable_end, float* acc0, float* acc1) {
  if (run_count == 1 && runs[0].begin == 0 && runs[0].end == lanes &&
      AccumulatePlaneBlocks<Lane, kFrames>(data, lanes, row, k_begin, k_end, segment_begin, first, readable_end, acc0, acc1))
    return;
  for (int r = 0; r < run_count; ++r)
    Passes<Lane, kFrames, false>(data, lanes, row, k_begin, k_end, segment_begin, first, runs[r].begin, runs[r].end, acc0, acc1);
}

// The planes of lane size class c, every segment with terms, summed into
// one accumulator per frame: a signal keeps its lane in every segment.
template <typename Lane, int kFrames>
void AccumulateLaneSize(const WaveletClip& clip, int c, int segments, const wavelet::SynthesisPairRow& row, const SamplingContext::Run* runs,
                        int run_count, float* acc0, float* acc1) {
  const std::uint8_t* readable_end = clip.payload() + clip.planes().payload_size;
  bool first = true;
  for (int s = 0; s < segments; ++s) {
    const int k_begin = s == 0 ? 0 : row.segment_end[s - 1], k_end = row.segment_end[s];
    if (k_end == k_begin) continue;  // no terms: the segment adds nothing
    const wclip::Plane& p = clip.plane(s, c);
    AccumulatePlane<Lane, kFrames>(clip.PlaneData<Lane>(p), p.lanes, row, k_begin, k_end, clip.SegmentBegin(s), first, runs, run_count,
                                   readable_end, acc0, acc1);
    first = false;
  }
}

// v_f[p] = base[p] + scale[p] * acc_f[j], p = first_lane + j the value
// position of lane j, over the selected runs: contiguous (value order is
// lane order), and a signal's only write.
template <int kFrames>
void ScatterLanes(const float* __restrict lane_scale, const float* __restrict base, const SamplingContext::Run* runs, int run_count,
                  const float* __restrict acc0, const float* __restrict acc1, float* __restrict v0, float* __restrict v1) {
  for (int r = 0; r < run_count; ++r)
    for (int j = runs[r].begin; j < runs[r].end; ++j) {
      v0[j] = base[j] + lane_scale[j] * acc0[j];
      if constexpr (kFrames == 2) v1[j] = base[j] + lane_scale[j] * acc1[j];
    }
}

}  // namespace

// Which animated signals the mask samples, and the runs of their lanes in each lane size.
void SamplingJob::SelectLanes() const {
  SamplingContext& ctx = *context;
  const int animated = static_cast<int>(clip->animated_count());
  if (joint_mask.empty()) {
    std::fill(ctx.selected_.begin(), ctx.selected_.begin() + animated, 1);
  } else {
    std::fill(ctx.selected_.begin(), ctx.selected_.begin() + animated, 0);
    const auto joints = clip->joints();
    for (int j = 0; j < clip->joint_count(); ++j) {
      if (Masked(joint_mask, j)) continue;
      for (int i = joints[j].first_signal; i < joints[j].first_signal + joints[j].signal_count; ++i)
        if (clip->signals()[i].flags & wclip::kAnimated) ctx.selected_[clip->signals()[i].index] = 1;
    }
    for (const wclip::FootEntry& foot : clip->feet())
      if (FootChainSampled(*skeleton, joint_mask, foot.joint))
        for (int a = 0; a < 3; ++a) ctx.selected_[foot.first_animated + a] = 1;
  }
  const std::uint16_t* lane_table = clip->lane_table();
  std::uint32_t run = 0;
  for (int c = 0; c < wclip::kLaneSizeCount; ++c) {
    const wclip::Plane& p = clip->plane(0, c);  // every segment's plane of size c has these lanes
    ctx.class_runs_[c][0] = run;
    bool open = false;
    for (std::uint32_t j = 0; j < p.lanes; ++j) {
      const bool on = ctx.selected_[lane_table[p.first_lane + j]] != 0;
      if (on && !open) ctx.runs_[run] = {static_cast<std::uint16_t>(j), static_cast<std::uint16_t>(j + 1)};
      else if (on) ctx.runs_[run].end = static_cast<std::uint16_t>(j + 1);
      else if (open) ++run;
      open = on;
    }
    if (open) ++run;
    ctx.class_runs_[c][1] = run;
  }
  ctx.have_selection_ = true;
}

int SamplingJob::DroppedLevels() const { return std::clamp(level_of_detail, 0, clip->detail_levels()); }

// DecodeFrames for a resident clip (resident_decode.h): from the block the
// context keeps while playback stays in or next to it, else read directly.
void SamplingJob::DecodeResident(int frame, int frames, int first, float blend) const {
  SamplingContext& ctx = *context;
  float* v0 = ctx.values_[first].data();
  float* v1 = frames == 2 ? ctx.values_[1].data() : nullptr;
  const int block = detail::ResidentBlockOf(*clip, frame);
  // A streamed clip whose block has not arrived samples its keys alone.
  const bool keys_only = DroppedLevels() > 0 || !clip->BlockPresent(block);
  const std::size_t signals = clip->animated_count();
  const detail::ResidentBlockView cursor{ctx.block_values_.data(), ctx.block_values_.data() + signals, ctx.block_values_.data() + 2 * signals};
  const bool playing = ctx.last_block_ >= block - 1 && ctx.last_block_ <= block + 1;
  ctx.last_block_ = block;
  if ((ctx.block_ != block || ctx.block_keys_only_ != keys_only) && playing) {
    detail::DecodeResidentBlock(*clip, block, keys_only, cursor);
    ctx.block_ = block;
    ctx.block_keys_only_ = keys_only;
  }
  if (ctx.block_ == block && ctx.block_keys_only_ == keys_only) {
    detail::ResidentFramesFromBlock(*clip, block, frame, ctx.selected_.data(), cursor, v0, v1);
  } else {
    detail::PrefetchResidentFrames(*clip, frame, keys_only);
    ctx.block_ = -1;  // its buffer is the seek's scratch
    detail::DecodeResidentFrames(*clip, frame, ctx.selected_.data(), keys_only, ctx.block_values_.data(), v0, v1);
  }
  if (blend >= 0.0f)
    for (std::size_t a = 0; a < signals; ++a) v0[a] += blend * (v1[a] - v0[a]);
}

// Decodes the selected signals at `frame` into values_[first] and, when
// `frames` is 2, at frame + 1 into values_[1] (first is then 0), in one pass.
// With `blend` >= 0 (frames 2), decodes instead the blend (1 - blend) x_f +
// blend x_f+1 into values_[0] alone: the two rows' weights blended, one
// accumulator (the sampler's path for a seek, where no frame is reused).
void SamplingJob::DecodeFrames(int frame, int frames, int first, float blend) const {
  if (clip->resident()) return DecodeResident(frame, frames, first, blend);
  SamplingContext& ctx = *context;
  // Dropped levels of detail: the finest detail segments are left out (read as 0).
  const int n = clip->frame_count(), segments = clip->levels() + 1 - DroppedLevels();
  // The per-lane tables are read after the rows: start fetching them now.
  PrefetchRange(clip->lane_scales(), std::size_t{4} * clip->planes().lane_count);
  PrefetchRange(clip->approximation_bases(), std::size_t{4} * clip->animated_count());
  wavelet::SynthesisPairRow row;
  if (frames == 2) {
    wavelet::SynthesisPairWeightsFast(n, clip->levels(), frame, &row);
  } else {
    wavelet::SynthesisRow r0;
    wavelet::SynthesisWeightsFast(n, clip->levels(), frame, &r0);
    wavelet::MergeSynthesisRows(r0, nullptr, clip->levels() + 1, &row);
  }
  if (blend >= 0.0f) {
    for (int k = 0; k < row.count; ++k) row.weight[0][k] = (1.0f - blend) * row.weight[0][k] + blend * row.weight[1][k];
    frames = 1;
  }
  // A coefficient of segment s is worth lane * step * gain_s: the gains go
  // in the weights, so that one accumulator serves every segment and the
  // lane scale is the step alone.
  for (int s = 0, k = 0; s < segments; ++s)
    for (const float gain = clip->segment_gain(s); k < row.segment_end[s]; ++k) {
      row.weight[0][k] *= gain;
      if (frames == 2) row.weight[1][k] *= gain;
    }

  // Every plane row the pose needs is known now: ask for them all before
  // reading any, so that cold misses overlap instead of queueing. A
  // segment's terms are a few neighbouring coefficients, increasing: their
  // rows are one short run of the plane, fetched as one range.
  for (int s = 0; s < segments; ++s) {
    const int k_begin = s == 0 ? 0 : row.segment_end[s - 1], k_end = row.segment_end[s];
    if (k_end == k_begin) continue;
    const std::size_t span_rows = std::size_t{row.index[k_end - 1]} - row.index[k_begin] + 1;
    for (int c = 0; c < wclip::kLaneSizeCount; ++c) {
      const wclip::Plane& p = clip->plane(s, c);
      const std::size_t row_bytes = std::size_t{p.lanes} * p.lane_bytes;
      if (row_bytes == 0) continue;
      const auto* data = clip->PlaneData<char>(p);
      if (span_rows <= 2 * static_cast<std::size_t>(k_end - k_begin))
        PrefetchRange(PlaneRow(data, row_bytes, row.index[k_begin], clip->SegmentBegin(s)), span_rows * row_bytes);
      else  // spread out (not the rows SynthesisWeights gives today): row by row
        for (int k = k_begin; k < k_end; ++k) PrefetchRange(PlaneRow(data, row_bytes, row.index[k], clip->SegmentBegin(s)), row_bytes);
    }
  }

  float* v0 = ctx.values_[first].data();
  float* v1 = ctx.values_[1].data();
  // A signal's value is its approximation offset (the approximation weights
  // of a row sum to 1) plus its lane's sum: ScatterLanes writes both, once
  // per signal. A signal storing no lanes (every width 0; after the lanes in
  // value order) is its base alone.
  const float* base = clip->approximation_bases();
  const std::size_t animated = clip->animated_count(), lane_count = clip->planes().lane_count;
  if (lane_count < animated) {
    std::memcpy(v0 + lane_count, base + lane_count, (animated - lane_count) * sizeof(float));
    if (frames == 2) std::memcpy(v1 + lane_count, base + lane_count, (animated - lane_count) * sizeof(float));
  }
  float* acc0 = ctx.accumulator_[0].data();
  float* acc1 = ctx.accumulator_[1].data();
  for (int c = 0; c < wclip::kLaneSizeCount; ++c) {
    const wclip::Plane& p = clip->plane(0, c);
    const SamplingContext::Run* runs = ctx.runs_.data() + ctx.class_runs_[c][0];
    const int run_count = static_cast<int>(ctx.class_runs_[c][1] - ctx.class_runs_[c][0]);
    if (run_count == 0) continue;  // nothing selected
    switch (p.lane_bytes * 2 + (frames == 2)) {
      case 8: AccumulateLaneSize<std::int32_t, 1>(*clip, c, segments, row, runs, run_count, acc0, acc1); break;
      case 9: AccumulateLaneSize<std::int32_t, 2>(*clip, c, segments, row, runs, run_count, acc0, acc1); break;
      case 4: AccumulateLaneSize<std::int16_t, 1>(*clip, c, segments, row, runs, run_count, acc0, acc1); break;
      case 5: AccumulateLaneSize<std::int16_t, 2>(*clip, c, segments, row, runs, run_count, acc0, acc1); break;
      case 2: AccumulateLaneSize<std::int8_t, 1>(*clip, c, segments, row, runs, run_count, acc0, acc1); break;
      default: AccumulateLaneSize<std::int8_t, 2>(*clip, c, segments, row, runs, run_count, acc0, acc1); break;
    }
    const std::size_t lane0 = p.first_lane;  // the lane size's first value position
    if (frames == 2) ScatterLanes<2>(clip->lane_scales() + lane0, base + lane0, runs, run_count, acc0, acc1, v0 + lane0, v1 + lane0);
    else ScatterLanes<1>(clip->lane_scales() + lane0, base + lane0, runs, run_count, acc0, acc1, v0 + lane0, v1 + lane0);
  }
}

namespace {

// Moves each sampled, corrected foot onto (decoded foot position + correction).
void ApplyFootCorrections(const WaveletClip& clip, const Skeleton& skeleton, std::span<const std::uint8_t> mask, const float* v0,
                          const float* v1, float alpha, std::span<Transform> pose) {
  for (std::size_t f = 0; f < clip.feet().size(); ++f) {
    const int foot = clip.feet()[f].joint;
    if (!FootChainSampled(skeleton, mask, foot)) continue;
    const int knee = skeleton.joints[foot].parent, hip = skeleton.joints[knee].parent;
    const int up = skeleton.joints[hip].parent;
    Transform parent;  // model-space transform of the hip's parent: compose upwards
    for (int j = up; j >= 0; j = skeleton.joints[j].parent) parent = Compose(pose[j], parent);
    const Transform foot_model = Compose(Compose(Compose(parent, pose[hip]), pose[knee]), pose[foot]);
    glm::vec3 correction;
    for (int a = 0; a < 3; ++a) {
      const int slot = clip.value_positions()[clip.feet()[f].first_animated + a];
      correction[a] = v1 ? v0[slot] + alpha * (v1[slot] - v0[slot]) : v0[slot];
    }
    TwoBoneIk<float>(parent, &pose[hip], &pose[knee], pose[foot], foot_model.translation + correction);
  }
}

}  // namespace

bool SamplingJob::Validate() const {
  if (clip == nullptr || clip->empty() || skeleton == nullptr || context == nullptr) return false;
  if (skeleton->joint_count() != clip->joint_count()) return false;
  if (output.size() < static_cast<std::size_t>(clip->joint_count())) return false;
  if (!joint_mask.empty() && joint_mask.size() < static_cast<std::size_t>(clip->joint_count())) return false;
  if (base_pose != nullptr && !base_pose->Fits(*clip)) return false;
  return context->Fits(*clip);
}

// The tables the conversion reads after the decode: fetched while the rows
// are decoded (with the clip cold, 15-20 % faster; docs/benchmarks.md#runtime).
// With a base pose the conversion reads its arrays only (not the joint,
// signal and constant tables: fetching those too made the
// clip-flushed sample 3-5 % slower at 0 levels, bandwidth the rows and the
// base pose need).
void SamplingJob::PrefetchConversion() const {
  if (base_pose == nullptr) {
    PrefetchRange(clip->joints().data(), clip->joints().size_bytes());
    PrefetchRange(clip->signals().data(), clip->signals().size_bytes());
    PrefetchRange(clip->constants().data(), clip->constants().size_bytes());
    return;
  }
  PrefetchRange(base_pose->static_joints().data(), base_pose->static_joints().size_bytes());
  PrefetchRange(base_pose->static_transforms().data(), base_pose->static_transforms().size_bytes());
  PrefetchRange(base_pose->animated_joints().data(), base_pose->animated_joints().size_bytes());
  PrefetchRange(base_pose->animated_rotation_sources().data(), base_pose->animated_rotation_sources().size_bytes());
  PrefetchRange(base_pose->slots().data(), base_pose->slots().size_bytes());
  PrefetchRange(base_pose->signal_slots().data(), base_pose->signal_slots().size_bytes());
  PrefetchRange(base_pose->slot_begin().data(), base_pose->slot_begin().size_bytes());
}

bool SamplingJob::Run() const {
  // First, before anything waits on the clip's header: the base pose's
  // arrays do not depend on it.
  if (clip != nullptr && !clip->empty()) PrefetchConversion();
  if (!Validate()) return false;
  SamplingContext& ctx = *context;
  int frame;
  float alpha;
  ClipFrameAt(*clip, time, loop, &frame, &alpha);
  const bool need_next = alpha > 0.0f;
  const std::size_t joints = static_cast<std::size_t>(clip->joint_count());
  const bool same_mask = joint_mask.empty() ? ctx.mask_empty_ : !ctx.mask_empty_ && std::memcmp(joint_mask.data(), ctx.mask_.data(), joints) == 0;
  if (ctx.level_of_detail_ != DroppedLevels()) {
    ctx.Invalidate();
    ctx.level_of_detail_ = DroppedLevels();
  }
  if (ctx.clip_id_ != clip->content_id() || !ctx.have_selection_ || !same_mask) {
    ctx.Invalidate();
    ctx.clip_id_ = clip->content_id();
    ctx.mask_empty_ = joint_mask.empty();
    if (!joint_mask.empty()) std::memcpy(ctx.mask_.data(), joint_mask.data(), joints);
    SelectLanes();
  }
  if (frame == ctx.frame_) {
    if (need_next && !ctx.have_next_) DecodeFrames(frame + 1, 1, 1);
    ctx.have_next_ = ctx.have_next_ || need_next;
  } else if (frame == ctx.frame_ + 1 && ctx.have_next_) {  // forward by one stored frame: the old "next" is the new "current"
    std::swap(ctx.values_[0], ctx.values_[1]);
    if (need_next) DecodeFrames(frame + 1, 1, 1);
    ctx.have_next_ = need_next;
  } else if (need_next && frame != ctx.seek_frame_ && frame != ctx.seek_frame_ + 1) {
    // A seek between two stored frames: decode the blend alone and cache no
    // frame, but remember where, so that playing on from it fills the cache.
    DecodeFrames(frame, 2, 0, alpha);
    ctx.have_next_ = false;
    ctx.seek_frame_ = frame;
    frame = -1;
  } else if (need_next) {
    DecodeFrames(frame, 2, 0);
    ctx.have_next_ = true;
  } else {
    DecodeFrames(frame, 1, 0);
    ctx.have_next_ = false;
  }
  const bool blended = frame < 0;
  ctx.frame_ = frame;
  const float* v1 = need_next && !blended ? ctx.values_[1].data() : nullptr;
  SignalsToLocalPose(*clip, *skeleton, base_pose, ctx.values_[0].data(), v1, alpha, joint_mask, output);
  if (!clip->feet().empty()) ApplyFootCorrections(*clip, *skeleton, joint_mask, ctx.values_[0].data(), v1, alpha, output);
  return true;
}

}  // namespace wavanim
