#include "wavanim/bake/codec/wavelet_clip_writer.h"

#include <algorithm>
#include <cstring>

#include "wavanim/bake/binary_io.h"
#include "wavanim/bake/codec/range_encoder.h"
#include "wavanim/runtime/coefficient_coding.h"
#include "wavanim/runtime/coefficient_planes.h"
#include "wavanim/bake/error.h"
#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/wavelet.h"

namespace wavanim {

namespace {

void F32(ByteWriter& w, float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, 4);
  w.U32(bits);
}
void U16(ByteWriter& w, std::uint16_t v) {
  w.U8(static_cast<std::uint8_t>(v & 0xFF));
  w.U8(static_cast<std::uint8_t>(v >> 8));
}

std::uint64_t Fnv1a64(const char* data, std::size_t size) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

int DetailWidth(const std::int32_t* q, int count) {
  std::int64_t lo = 0, hi = 0;
  for (int i = 0; i < count; ++i) lo = std::min<std::int64_t>(lo, q[i]), hi = std::max<std::int64_t>(hi, q[i]);
  if (lo == 0 && hi == 0) return 0;
  int w = 1;
  while (lo < -(std::int64_t{1} << (w - 1)) || hi > (std::int64_t{1} << (w - 1)) - 1) ++w;
  return w;
}

int ApproximationWidth(const std::int32_t* q, int count, std::int32_t* bias) {
  if (count == 0) {
    *bias = 0;
    return 0;
  }
  const auto [lo, hi] = std::minmax_element(q, q + count);
  *bias = *lo;
  const std::int64_t range = static_cast<std::int64_t>(*hi) - *lo;
  int w = 0;
  while ((std::int64_t{1} << w) - 1 < range) ++w;
  return w;
}

std::string WriteSkeletonSection(const Skeleton& skeleton, double source_unit_in_metres) {
  ByteWriter w;
  w.U32(static_cast<std::uint32_t>(skeleton.joints.size()));
  w.U32(static_cast<std::uint32_t>(skeleton.end_sites.size()));
  w.U32(static_cast<std::uint32_t>(skeleton.channels.size()));
  w.U32(0);
  w.F64(source_unit_in_metres);
  for (const Joint& j : skeleton.joints) {
    if (j.name.size() > 0xFFFF) throw Error("joint name longer than 65535 bytes");
    U16(w, static_cast<std::uint16_t>(j.name.size()));
    for (const char c : j.name) w.U8(static_cast<std::uint8_t>(c));
    w.U32(static_cast<std::uint32_t>(j.parent));
    for (int a = 0; a < 3; ++a) F32(w, j.rest.translation[a]);
    F32(w, j.rest.rotation.x), F32(w, j.rest.rotation.y), F32(w, j.rest.rotation.z), F32(w, j.rest.rotation.w);
    for (int a = 0; a < 3; ++a) F32(w, j.rest.scale[a]);
    w.U8(static_cast<std::uint8_t>(j.rotation_order));
    const glm::quat identity(1, 0, 0, 0);
    const bool frames = j.pre_rotation != identity || j.post_rotation != identity;
    w.U8(frames ? 1 : 0);
    if (frames) {
      for (const glm::quat& q : {j.pre_rotation, j.post_rotation}) F32(w, q.x), F32(w, q.y), F32(w, q.z), F32(w, q.w);
    }
  }
  for (const EndSite& e : skeleton.end_sites) {
    w.U32(static_cast<std::uint32_t>(e.parent));
    for (int a = 0; a < 3; ++a) F32(w, e.offset[a]);
  }
  for (const Channel& c : skeleton.channels) {
    w.U32(static_cast<std::uint32_t>(c.joint));
    w.U8(static_cast<std::uint8_t>(c.type));
    w.U8(c.has_limits ? 1 : 0);
    F32(w, c.lower);
    F32(w, c.upper);
  }
  return std::move(w.bytes());
}

std::string WriteWaveletClip(const WaveletClipContents& c) {
  using namespace wclip;
  const Skeleton& skeleton = *c.skeleton;
  const int n = c.frame_count, L = c.levels, segments = L + 1;
  int begin[kMaxSegments + 1];
  begin[0] = 0;
  for (int s = 1; s <= segments; ++s) begin[s] = wavelet::ApproximationLength(n, L - s + 1);
  begin[segments] = n;

  // The animated table, then the payload (its size fixes the offsets): one
  // range-coded stream per signal, or the coefficient planes.
  std::vector<AnimatedEntry> entries(c.animated.size());
  for (std::size_t a = 0; a < c.animated.size(); ++a) {
    const QuantisedSignal& q = c.animated[a];
    for (int s = 0; s < segments; ++s)
      if (q.width[s] > kMaxWidth) throw Error("coefficient width " + std::to_string(q.width[s]) + " exceeds the format's " + std::to_string(kMaxWidth));
    AnimatedEntry& e = entries[a];
    e.step = q.step;
    e.approximation_bias = q.approximation_bias;
    std::memcpy(e.width, q.width, kMaxSegments);
  }
  std::string payload;
  if (c.entropy_coded) {
    for (std::size_t a = 0; a < c.animated.size(); ++a) {
      rc::RangeEncoder encoder;
      std::vector<std::int32_t> values = c.animated[a].q;
      CodeCoefficients(encoder, values.data(), begin, segments);
      const std::string stream = encoder.Finish();
      entries[a].stream_offset = static_cast<std::uint32_t>(payload.size());
      entries[a].coded_size = static_cast<std::uint32_t>(stream.size());
      payload += stream;
    }
    payload.append(kPayloadPadding, '\0');
  } else {
    const PlaneLayout layout = ComputePlaneLayout(entries, L, begin);
    if (layout.payload_size > 0x1FFFFFFFull) throw Error("clip payload exceeds 512 MiB");
    payload.assign(layout.payload_size, '\0');
    auto* bytes = reinterpret_cast<std::uint8_t*>(payload.data());
    WriteLaneTables(layout, entries, c.segment_gain, bytes);
    for (std::size_t a = 0; a < c.animated.size(); ++a)
      if (!WriteSignalLanes(layout, entries, static_cast<int>(a), begin, c.animated[a].q.data(), bytes))
        throw Error("wavelet clip writer: a coefficient of animated signal " + std::to_string(a) + " does not fit its width");
  }
  if (payload.size() > 0x1FFFFFFFull) throw Error("clip payload exceeds 512 MiB");

  const std::string skeleton_section = c.embed_skeleton ? WriteSkeletonSection(skeleton, c.source_unit_in_metres) : std::string();
  auto align = [](std::uint32_t x) { return (x + kAlignment - 1) / kAlignment * kAlignment; };
  Header h{};
  std::memcpy(h.magic, kMagic, 4);
  h.version = kVersion;
  h.byte_order = kByteOrderMark;
  h.skeleton_hash = skeleton.LayoutHash();
  h.frame_count = static_cast<std::uint32_t>(n);
  h.sample_rate = c.sample_rate;
  h.joint_count = static_cast<std::uint16_t>(skeleton.joint_count());
  h.signal_count = static_cast<std::uint16_t>(c.signals.size());
  h.animated_count = static_cast<std::uint16_t>(c.animated.size());
  h.levels = static_cast<std::uint8_t>(L);
  h.flags = static_cast<std::uint8_t>((c.embed_skeleton ? kHasSkeleton : 0) | (c.feet.empty() ? 0 : kHasFootCorrection) |
                                      (c.entropy_coded ? kEntropyCoded : 0));
  std::uint32_t at = sizeof(Header);
  h.joint_table_offset = at;
  at = align(at + sizeof(JointEntry) * h.joint_count);
  h.signal_table_offset = c.signals.empty() ? 0 : at;
  at = align(at + sizeof(SignalEntry) * h.signal_count);
  h.animated_table_offset = c.animated.empty() ? 0 : at;
  at = align(at + sizeof(AnimatedEntry) * h.animated_count);
  std::vector<float> constants;
  for (const auto& sig : c.signals)
    if (!sig.animated) constants.push_back(sig.constant);
  h.constant_count = static_cast<std::uint32_t>(constants.size());
  h.constant_table_offset = constants.empty() ? 0 : at;
  at = align(at + sizeof(float) * h.constant_count);
  h.foot_table_offset = c.feet.empty() ? 0 : at;
  h.foot_count = static_cast<std::uint32_t>(c.feet.size());
  at = align(at + sizeof(FootEntry) * h.foot_count);
  h.payload_offset = at;
  h.payload_size = static_cast<std::uint32_t>(payload.size());
  at = align(at + h.payload_size);
  if (c.embed_skeleton) {
    h.skeleton_offset = at;
    h.skeleton_size = static_cast<std::uint32_t>(skeleton_section.size());
    at = align(at + h.skeleton_size);
  }
  h.total_size = at;
  for (int s = 0; s < kMaxSegments; ++s) h.segment_gain[s] = c.segment_gain[s];

  std::string out(at, '\0');
  auto put = [&out](std::uint32_t offset, const void* data, std::size_t size) { std::memcpy(out.data() + offset, data, size); };
  // Joint table.
  int signal = 0;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    JointEntry e{};
    e.first_signal = static_cast<std::uint16_t>(signal);
    while (signal < static_cast<int>(c.signals.size()) && c.signals[signal].joint == j) ++signal;
    e.signal_count = static_cast<std::uint8_t>(signal - e.first_signal);
    e.rotation_source = static_cast<std::uint8_t>(c.rotation_source[j]);
    put(h.joint_table_offset + sizeof(JointEntry) * j, &e, sizeof e);
  }
  if (signal != static_cast<int>(c.signals.size())) throw Error("wavelet clip writer: signals are not sorted by joint");
  std::uint16_t next_constant = 0;
  for (std::size_t i = 0; i < c.signals.size(); ++i) {
    SignalEntry e{};
    e.kind = static_cast<std::uint8_t>(c.signals[i].kind);
    e.flags = c.signals[i].animated ? kAnimated : 0;
    e.index = c.signals[i].animated ? static_cast<std::uint16_t>(c.signals[i].animated_index) : next_constant++;
    put(h.signal_table_offset + sizeof(SignalEntry) * i, &e, sizeof e);
  }
  if (!constants.empty()) put(h.constant_table_offset, constants.data(), sizeof(float) * constants.size());
  if (!entries.empty()) put(h.animated_table_offset, entries.data(), sizeof(AnimatedEntry) * entries.size());
  for (std::size_t f = 0; f < c.feet.size(); ++f) {
    FootEntry e{};
    e.joint = static_cast<std::uint16_t>(c.feet[f].joint);
    e.first_animated = static_cast<std::uint32_t>(c.feet[f].first_animated);
    put(h.foot_table_offset + sizeof(FootEntry) * f, &e, sizeof e);
  }
  put(h.payload_offset, payload.data(), payload.size());
  if (c.embed_skeleton) put(h.skeleton_offset, skeleton_section.data(), skeleton_section.size());
  put(0, &h, sizeof h);
  h.content_id = Fnv1a64(out.data() + 32, out.size() - 32);
  put(0, &h, sizeof h);
  h.checksum = Crc32(out.data() + 16, out.size() - 16);
  put(0, &h, sizeof h);
  return out;
}

}  // namespace wavanim
