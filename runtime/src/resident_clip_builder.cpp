#include "wavanim/runtime/resident_clip_builder.h"

#include <algorithm>
#include <cstddef>
#include <cstring>

#include "wavanim/runtime/packed_clip_builder.h"

namespace wavanim {

namespace {

using namespace wclip;

// ORs the low `width` bits of v into `data` at `bit` (LSB first); the bytes
// must be zero there and readable 8 bytes on.
void PutBits(std::uint8_t* data, std::uint64_t bit, int width, std::uint64_t v) {
  if (width == 0) return;
  v &= (std::uint64_t{1} << width) - 1;
  std::uint64_t word;
  std::memcpy(&word, data + (bit >> 3), sizeof word);
  word |= v << (bit & 7);
  std::memcpy(data + (bit >> 3), &word, sizeof word);
}

}  // namespace

std::string ResidentClipBuilder::Prepare(const WaveletClip& packed, const Options& options) {
  *this = ResidentClipBuilder();
  options_ = options;
  if (packed.empty()) return "the clip is empty";
  if (packed.resident()) return "the clip is already resident";
  if (packed.levels() != 0)
    return "the resident form stores clips without wavelet levels; this one has " + std::to_string(packed.levels()) + " (bake with --levels 0)";
  const int n = packed.frame_count(), K = kResidentBlockFrames;
  const std::uint32_t A = static_cast<std::uint32_t>(packed.animated_count());
  const int key_count = ResidentKeyCount(n, K);
  q_.resize(A);
  signals_.resize(A);
  std::uint64_t key_row_bits = 0;
  const double gain0 = packed.segment_gain(0);
  for (std::uint32_t a = 0; a < A; ++a) {
    q_[a].resize(n);
    packed.ReadQuantised(static_cast<int>(a), q_[a].data());
    std::int64_t lo = q_[a][0], hi = q_[a][0];
    for (int k = 0; k < key_count; ++k) {
      const std::int64_t v = q_[a][ResidentKeyFrame(k, n, K)];
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    const int key_width = UnsignedBitWidth(hi - lo);
    if (key_width > kMaxWidth) return "animated signal " + std::to_string(a) + ": its keys span more than " + std::to_string(kMaxWidth) + " bits";
    ResidentSignal& r = signals_[a];
    r.scale = static_cast<float>(static_cast<double>(packed.animated()[a].step) * gain0);
    r.key_minimum = static_cast<std::int32_t>(lo);
    r.key_bit = static_cast<std::uint32_t>(key_row_bits);
    r.key_width = static_cast<std::uint8_t>(key_width);
    key_row_bits += key_width;
  }
  // (Parts of one block for now: the block lengths are what is needed until
  // the block sizes are known and the parts chosen, below.)
  if (!ComputeResidentLayout(n, A, key_row_bits, 1, &layout_)) return "the key rows exceed the format's 4 GiB";

  // Every signal's residuals (0 at the keys), then its prediction from an
  // earlier signal's, then the widths per block and the width base (the codes
  // reach 15 above it).
  const std::uint32_t blocks = layout_.block_count;
  std::vector<std::vector<std::int32_t>> residual(A, std::vector<std::int32_t>(static_cast<std::size_t>(n), 0));
  for (std::uint32_t a = 0; a < A; ++a)
    for (std::uint32_t b = 0; b < blocks; ++b) {
      const int first = ResidentKeyFrame(static_cast<int>(b), n, K), len = ResidentBlockLength(layout_, static_cast<int>(b), n);
      const std::int64_t k0 = q_[a][first], d = std::int64_t{q_[a][first + len]} - k0;
      for (int j = 1; j < len; ++j) {
        const std::int64_t r = q_[a][first + j] - (k0 + ResidentPrediction(d, j, len));
        if (r <= -kMaxResidentResidual / 2 || r >= kMaxResidentResidual / 2) return "animated signal " + std::to_string(a) + ": a residual exceeds 2^25";
        residual[a][first + j] = static_cast<std::int32_t>(r);
      }
    }
  // The stored residuals of signal a with a given prediction, and their bits.
  auto stored = [&](std::uint32_t a, int reference, int weight, std::vector<std::int32_t>* out) {
    out->resize(static_cast<std::size_t>(n));
    for (int t = 0; t < n; ++t)
      (*out)[t] = residual[a][t] - (reference ? ResidualPrediction(weight, residual[a - reference][t]) : 0);
  };
  auto block_widths = [&](const std::vector<std::int32_t>& r, std::uint8_t* widths_of_blocks) {
    std::uint64_t bits = 0;
    for (std::uint32_t b = 0; b < blocks; ++b) {
      const int first = ResidentKeyFrame(static_cast<int>(b), n, K), len = ResidentBlockLength(layout_, static_cast<int>(b), n);
      std::int64_t lo = 0, hi = 0;
      for (int j = 1; j < len; ++j) lo = std::min<std::int64_t>(lo, r[first + j]), hi = std::max<std::int64_t>(hi, r[first + j]);
      const int w = SignedBitWidth(lo, hi);
      if (widths_of_blocks) widths_of_blocks[b] = static_cast<std::uint8_t>(std::min(w, 255));
      bits += static_cast<std::uint64_t>(w) * (len - 1);
    }
    return bits;
  };
  std::vector<std::uint8_t> widths(std::size_t{blocks} * A, 0), row(blocks);
  std::vector<std::int64_t> bound(A, 0);  // as CheckResidentPart bounds the residuals
  stored_.resize(A);
  std::vector<std::int32_t> trial;
  for (std::uint32_t a = 0; a < A; ++a) {
    int best_reference = 0, best_weight = 0;
    std::uint64_t best_bits = block_widths(residual[a], nullptr);
    if (options_.predict_residuals) {
      for (int reference = 1; reference <= static_cast<int>(std::min<std::uint32_t>(a, kMaxResidentReference)); ++reference) {
        const std::vector<std::int32_t>& x = residual[a - reference];
        double xy = 0, xx = 0;
        for (int t = 0; t < n; ++t) xy += double(x[t]) * residual[a][t], xx += double(x[t]) * x[t];
        if (xx <= 0) continue;
        const long centre = std::lround(std::clamp(32.0 * xy / xx, -128.0, 127.0));
        for (long weight = std::max(-128L, centre - 1); weight <= std::min(127L, centre + 1); ++weight) {
          if (weight == 0) continue;
          stored(a, reference, static_cast<int>(weight), &trial);
          const std::uint64_t bits = block_widths(trial, nullptr);
          if (bits < best_bits) best_bits = bits, best_reference = reference, best_weight = static_cast<int>(weight);
        }
      }
    }
    // The stored residuals with a prediction, their widths per block into
    // `row`, the widest, and the bound CheckResidentPart will put on them.
    int widest = 0;
    std::int64_t limit = 0;
    auto store = [&](int reference, int weight) {
      stored(a, reference, weight, &stored_[a]);
      block_widths(stored_[a], row.data());
      widest = blocks ? *std::max_element(row.begin(), row.end()) : 0;
      limit = widest ? std::int64_t{1} << (widest - 1) : 0;
      if (reference) limit += (std::abs(std::int64_t{weight}) * bound[a - reference] + 16) / 32 + 1;
    };
    store(best_reference, best_weight);
    if (widest > kMaxWidth || limit >= kMaxResidentResidual) {  // no prediction then
      best_reference = 0, best_weight = 0;
      store(0, 0);
      if (widest > kMaxWidth) return "animated signal " + std::to_string(a) + ": a residual needs more than " + std::to_string(kMaxWidth) + " bits";
    }
    bound[a] = limit;
    signals_[a].reference = static_cast<std::uint8_t>(best_reference);
    signals_[a].weight = static_cast<std::int8_t>(best_weight);
    for (std::uint32_t b = 0; b < blocks; ++b) widths[std::size_t{b} * A + a] = row[b];
    signals_[a].width_base = static_cast<std::uint8_t>(std::max(0, widest - (kResidentWidthCodes - 1)));
  }
  codes_.resize(widths.size());
  block_offset_.resize(std::size_t{blocks} + 1);
  // Block sizes, then the streaming parts (about kResidentPartBytes each, at
  // most kMaxResidentParts), then the layout with its part table.
  std::vector<std::uint64_t> block_bytes(blocks);
  std::uint64_t all_blocks = 0;
  for (std::uint32_t b = 0; b < blocks; ++b) {
    const int interior = ResidentBlockLength(layout_, static_cast<int>(b), n) - 1;
    std::uint64_t bits = 0;
    for (std::uint32_t a = 0; a < A; ++a) {
      const std::size_t i = std::size_t{b} * A + a;
      const int w = std::max<int>(widths[i], signals_[a].width_base);
      codes_[i] = static_cast<std::uint8_t>(w - signals_[a].width_base);
      bits += static_cast<std::uint64_t>(w) * interior;
    }
    block_bytes[b] = WidthCodeBytes(A) + (bits + 7) / 8;
    all_blocks += block_bytes[b];
    if (all_blocks > 0x1FFFFFFFull) return "clip payload exceeds 512 MiB";
  }
  std::uint32_t blocks_per_part = 0;
  if (blocks > 0) {
    const std::uint64_t by_size = (blocks * std::uint64_t{kResidentPartBytes} + all_blocks - 1) / std::max<std::uint64_t>(all_blocks, 1);
    blocks_per_part = static_cast<std::uint32_t>(std::clamp<std::uint64_t>(by_size, (blocks + kMaxResidentParts - 1) / kMaxResidentParts, blocks));
  }
  if (!ComputeResidentLayout(n, A, key_row_bits, blocks_per_part, &layout_)) return "the key rows exceed the format's 4 GiB";
  std::uint64_t at = layout_.blocks_offset;
  for (std::uint32_t b = 0; b < blocks; ++b) {
    block_offset_[b] = static_cast<std::uint32_t>(at);
    at += block_bytes[b];
    // A part ends with padding, as the payload does: a sampler's 8-byte reads
    // of its last block never touch the next part (which may be arriving).
    if (b + 1 < blocks && PartOfBlock(layout_, b + 1) != PartOfBlock(layout_, b)) at += kPayloadPadding;
  }
  block_offset_[blocks] = static_cast<std::uint32_t>(at);
  payload_size_ = static_cast<std::uint32_t>(at + kPayloadPadding);
  // The packed clip's tables but the animated one (the signal records replace it).
  const Header& h = packed.header();
  header_ = h;
  std::uint64_t end = sizeof(Header);
  auto section = [&end](std::uint64_t bytes, std::uint32_t* offset) {
    *offset = bytes == 0 ? 0 : static_cast<std::uint32_t>(end);
    end = AlignSection(end + bytes);
  };
  section(sizeof(JointEntry) * h.joint_count, &header_.joint_table_offset);
  section(sizeof(SignalEntry) * h.signal_count, &header_.signal_table_offset);
  header_.animated_table_offset = 0;
  section(sizeof(float) * h.constant_count, &header_.constant_table_offset);
  section(sizeof(FootEntry) * h.foot_count, &header_.foot_table_offset);
  annotation_size_ = static_cast<std::uint32_t>(packed.annotations().bytes().size());
  section(annotation_size_, &header_.annotation_offset);
  section(payload_size_, &header_.payload_offset);
  header_.payload_size = payload_size_;
  section(h.skeleton_size, &header_.skeleton_offset);
  if (end > 0xFFFFFFF0ull) return "the clip would exceed 4 GiB";
  header_.flags = static_cast<std::uint8_t>(h.flags | kResident);
  header_.total_size = static_cast<std::uint32_t>(end);
  header_.content_id = 0, header_.checksum = 0;
  total_size_ = end;
  packed_ = &packed;
  return {};
}

void ResidentClipBuilder::Write(std::span<std::byte> out) const {
  auto* file = reinterpret_cast<std::uint8_t*>(out.data());
  std::memset(file, 0, total_size_);
  const WaveletClip& packed = *packed_;
  const Header& from = packed.header();
  const Header& h = header_;
  const auto* source = reinterpret_cast<const std::uint8_t*>(&from);
  auto copy = [&](std::uint32_t to, std::uint32_t at, std::size_t bytes) {
    if (bytes) std::memcpy(file + to, source + at, bytes);
  };
  std::memcpy(file, &h, sizeof h);
  copy(h.joint_table_offset, from.joint_table_offset, sizeof(JointEntry) * h.joint_count);
  copy(h.signal_table_offset, from.signal_table_offset, sizeof(SignalEntry) * h.signal_count);
  copy(h.constant_table_offset, from.constant_table_offset, sizeof(float) * h.constant_count);
  copy(h.foot_table_offset, from.foot_table_offset, sizeof(FootEntry) * h.foot_count);
  copy(h.annotation_offset, from.annotation_offset, annotation_size_);
  copy(h.skeleton_offset, from.skeleton_offset, h.skeleton_size);
  const int n = packed.frame_count(), K = kResidentBlockFrames;
  const std::uint32_t A = static_cast<std::uint32_t>(signals_.size());

  std::uint8_t* payload = file + h.payload_offset;
  const ResidentHeader rh{layout_.block_frames, layout_.key_row_bits, layout_.key_count, layout_.block_count, layout_.blocks_per_part, layout_.part_count, 0, 0};
  std::memcpy(payload, &rh, sizeof rh);
  for (std::uint32_t a = 0; a < A; ++a) {
    const auto position = static_cast<std::uint16_t>(a);
    std::memcpy(payload + layout_.position_offset + 2 * a, &position, 2);
  }
  if (A > 0) std::memcpy(payload + layout_.signal_offset, signals_.data(), sizeof(ResidentSignal) * A);
  std::memcpy(payload + layout_.block_table_offset, block_offset_.data(), 4 * block_offset_.size());
  std::uint8_t* keys = payload + layout_.key_offset;
  for (std::uint32_t k = 0; k < layout_.key_count; ++k)
    for (std::uint32_t a = 0; a < A; ++a)
      PutBits(keys, std::uint64_t{k} * layout_.key_row_bits + signals_[a].key_bit, signals_[a].key_width,
              static_cast<std::uint64_t>(q_[a][ResidentKeyFrame(static_cast<int>(k), n, K)] - signals_[a].key_minimum));
  for (std::uint32_t b = 0; b < layout_.block_count; ++b) {
    std::uint8_t* block = payload + block_offset_[b];
    const int first = ResidentKeyFrame(static_cast<int>(b), n, K), len = ResidentBlockLength(layout_, static_cast<int>(b), n);
    std::uint64_t bit = std::uint64_t{WidthCodeBytes(A)} * 8;
    for (std::uint32_t a = 0; a < A; ++a) {
      const std::uint8_t code = codes_[std::size_t{b} * A + a];
      block[a / 2] = static_cast<std::uint8_t>(block[a / 2] | (code << ((a & 1) * 4)));
      const int w = signals_[a].width_base + code;
      for (int j = 1; j < len; ++j, bit += w) PutBits(block, bit, w, static_cast<std::uint64_t>(static_cast<std::int64_t>(stored_[a][first + j])));
    }
  }
  // The streaming checksums (the parts, then the coarse part, which holds the part table), then the file's.
  for (std::uint32_t p = 0; p < layout_.part_count; ++p) {
    const std::uint32_t crc = ResidentPartCrc(payload, payload_size_, layout_, p);
    std::memcpy(payload + layout_.part_table_offset + 4 * p, &crc, 4);
  }
  const std::uint32_t coarse = ResidentCoarseCrc(file, h.payload_offset, layout_);
  std::memcpy(payload + offsetof(ResidentHeader, coarse_crc), &coarse, 4);
  SealPackedClip(file);
}

std::string BuildResidentClip(const WaveletClip& packed, std::string* out, const ResidentClipBuilder::Options& options) {
  ResidentClipBuilder builder;
  if (std::string why = builder.Prepare(packed, options); !why.empty()) return why;
  // 16-byte aligned scratch, then copied out (a std::string's buffer has no alignment promise).
  struct alignas(16) Block { std::byte bytes[16]; };
  std::vector<Block> storage((builder.size() + 15) / 16);
  builder.Write({reinterpret_cast<std::byte*>(storage.data()), builder.size()});
  out->assign(reinterpret_cast<const char*>(storage.data()), builder.size());
  return {};
}

}  // namespace wavanim
