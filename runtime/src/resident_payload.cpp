#include "wavanim/runtime/resident_payload.h"

#include "wavanim/runtime/crc32.h"

#include <cmath>
#include <cstddef>
#include <vector>

namespace wavanim::wclip {

namespace {

std::string Where(std::uint64_t offset, const std::string& what) { return "payload byte " + std::to_string(offset) + ": " + what; }

}  // namespace

bool ComputeResidentLayout(int n, std::uint32_t signals, std::uint64_t key_row_bits, std::uint32_t blocks_per_part, ResidentLayout* out) {
  ResidentLayout l;
  l.signals = signals;
  l.block_frames = kResidentBlockFrames;
  l.key_count = static_cast<std::uint32_t>(ResidentKeyCount(n, kResidentBlockFrames));
  l.block_count = l.key_count - 1;
  l.blocks_per_part = blocks_per_part;
  l.part_count = l.block_count == 0 || blocks_per_part == 0 ? 0 : (l.block_count + blocks_per_part - 1) / blocks_per_part;
  if (key_row_bits > 0xFFFFFFFFull) return false;
  l.key_row_bits = static_cast<std::uint32_t>(key_row_bits);
  std::uint64_t at = AlignSection(sizeof(ResidentHeader));
  l.position_offset = static_cast<std::uint32_t>(at);
  at = AlignSection(at + std::uint64_t{2} * signals);
  l.signal_offset = static_cast<std::uint32_t>(at);
  at = AlignSection(at + sizeof(ResidentSignal) * std::uint64_t{signals});
  l.block_table_offset = static_cast<std::uint32_t>(at);
  at = AlignSection(at + std::uint64_t{4} * (l.block_count + 1));
  l.part_table_offset = static_cast<std::uint32_t>(at);
  at = AlignSection(at + std::uint64_t{4} * l.part_count);
  l.key_offset = static_cast<std::uint32_t>(at);
  const std::uint64_t key_bytes = (std::uint64_t{l.key_count} * key_row_bits + 7) / 8;
  at = AlignSection(at + key_bytes);
  if (at > 0xFFFFFFF0ull) return false;
  l.key_bytes = static_cast<std::uint32_t>(key_bytes);
  l.blocks_offset = static_cast<std::uint32_t>(at);
  *out = l;
  return true;
}

std::string CheckResidentCoarse(const std::uint8_t* payload, std::uint32_t payload_size, int n, std::uint32_t A, ResidentLayout* layout) {
  if (payload_size < sizeof(ResidentHeader) + kPayloadPadding) return Where(0, "shorter than the resident header and padding");
  ResidentHeader h;
  std::memcpy(&h, payload, sizeof h);
  if (h.block_frames != static_cast<std::uint32_t>(kResidentBlockFrames))
    return Where(0, "block length " + std::to_string(h.block_frames) + ", this runtime reads " + std::to_string(kResidentBlockFrames));
  ResidentLayout l;
  if (!ComputeResidentLayout(n, A, h.key_row_bits, h.blocks_per_part, &l)) return Where(4, "the key rows exceed the format's 4 GiB");
  if (h.key_count != l.key_count || h.block_count != l.block_count)
    return Where(8, "key and block counts do not match the " + std::to_string(n) + "-frame clip");
  if ((l.block_count == 0) != (h.blocks_per_part == 0) || h.part_count != l.part_count || l.part_count > kMaxResidentParts)
    return Where(16, "streaming parts: " + std::to_string(h.part_count) + " of " + std::to_string(h.blocks_per_part) + " blocks do not cover the " +
                         std::to_string(l.block_count) + " blocks in at most " + std::to_string(kMaxResidentParts));
  if (h.reserved != 0) return Where(28, "reserved field is not 0");
  if (std::uint64_t{l.blocks_offset} + kPayloadPadding > payload_size) return Where(l.blocks_offset, "the payload ends before its blocks");

  const auto* positions = reinterpret_cast<const std::uint16_t*>(payload + l.position_offset);
  const auto* records = reinterpret_cast<const ResidentSignal*>(payload + l.signal_offset);
  const auto* table = reinterpret_cast<const std::uint32_t*>(payload + l.block_table_offset);
  std::uint64_t key_bit = 0;
  for (std::uint32_t a = 0; a < A; ++a) {
    const std::uint64_t where = l.signal_offset + sizeof(ResidentSignal) * a;
    const std::string signal = "animated signal " + std::to_string(a);
    if (positions[a] != a) return Where(l.position_offset + 2 * a, signal + ": value position is not its index");
    const ResidentSignal& r = records[a];
    if (!std::isfinite(r.scale) || r.scale <= 0.0f) return Where(where, signal + ": scale is not positive and finite");
    if (r.key_bit != key_bit) return Where(where + 8, signal + ": key bit " + std::to_string(r.key_bit) + ", the earlier key widths add up to " + std::to_string(key_bit));
    if (r.key_width > kMaxWidth) return Where(where + 12, signal + ": key width exceeds " + std::to_string(kMaxWidth));
    if (r.width_base > kMaxWidth) return Where(where + 13, signal + ": width base exceeds " + std::to_string(kMaxWidth));
    if (r.reference > std::min<std::uint32_t>(a, kMaxResidentReference)) return Where(where + 14, signal + ": residual reference " + std::to_string(r.reference) + " reaches before the first signal or too far");
    if ((r.reference == 0) != (r.weight == 0)) return Where(where + 15, signal + ": a residual reference needs a non-zero weight, and only it");
    key_bit += r.key_width;
  }
  if (key_bit != h.key_row_bits) return Where(4, "key rows of " + std::to_string(h.key_row_bits) + " bits, the key widths add up to " + std::to_string(key_bit));
  // The block table: in order, each block at least its width codes, ending where the padding starts.
  if (table[0] != l.blocks_offset) return Where(l.block_table_offset, "the first block does not start after the keys");
  const std::uint32_t code_bytes = WidthCodeBytes(A);
  for (std::uint32_t b = 0; b < l.block_count; ++b)
    if (table[b + 1] < table[b] || table[b + 1] - table[b] < code_bytes || table[b + 1] > payload_size - kPayloadPadding)
      return Where(l.block_table_offset + 4ull * (b + 1), "block " + std::to_string(b) + " ends at " + std::to_string(table[b + 1]) + ", before its width codes end or past the payload");
  if (table[l.block_count] != payload_size - kPayloadPadding) return Where(l.block_table_offset + 4ull * l.block_count, "the blocks do not end where the padding starts");
  *layout = l;
  return {};
}

std::string CheckResidentPart(const std::uint8_t* payload, std::uint32_t payload_size, int n, const ResidentLayout& l, std::uint32_t part,
                              double max_magnitude) {
  const std::uint32_t A = l.signals;
  const auto* records = reinterpret_cast<const ResidentSignal*>(payload + l.signal_offset);
  const auto* table = reinterpret_cast<const std::uint32_t*>(payload + l.block_table_offset);
  const std::uint32_t code_bytes = WidthCodeBytes(A);
  std::vector<std::int64_t> residual_bound(A, 0);
  for (std::uint32_t b = PartFirstBlock(l, part); b < PartFirstBlock(l, part + 1); ++b) {
    const std::uint32_t begin = table[b];
    const std::uint8_t* block = payload + begin;
    const int interior = ResidentBlockLength(l, static_cast<int>(b), n) - 1;
    std::uint64_t bits = 0;
    for (std::uint32_t a = 0; a < A; ++a) {
      const ResidentSignal& r = records[a];
      const int width = r.width_base + WidthCode(block, static_cast<int>(a));
      if (width > kMaxWidth) return Where(begin + a / 2, "block " + std::to_string(b) + ", animated signal " + std::to_string(a) + ": residual width " + std::to_string(width) + " exceeds " + std::to_string(kMaxWidth));
      bits += static_cast<std::uint64_t>(width) * interior;
      // Every value is scale * (key minimum + key0 + prediction + residual):
      // bounded by the key minimum, twice the key range and the block's largest
      // residual (its width, plus what its reference's adds).
      std::int64_t bound = interior > 0 && width > 0 ? std::int64_t{1} << (width - 1) : 0;
      if (r.reference) bound += (std::abs(std::int64_t{r.weight}) * residual_bound[a - r.reference] + 16) / 32 + 1;
      if (bound >= kMaxResidentResidual) return Where(begin + a / 2, "block " + std::to_string(b) + ", animated signal " + std::to_string(a) + ": residuals can exceed 2^26");
      residual_bound[a] = bound;
      const double largest = static_cast<double>(r.scale) *
                             (std::abs(static_cast<double>(r.key_minimum)) + std::ldexp(2.0, r.key_width) + static_cast<double>(bound));
      if (!(largest <= max_magnitude)) return Where(begin + a / 2, "block " + std::to_string(b) + ", animated signal " + std::to_string(a) + ": values exceed the decodable magnitude");
    }
    const bool ends_part = b + 1 < l.block_count && PartOfBlock(l, b + 1) != part;  // then kPayloadPadding zero bytes follow
    const std::uint64_t data_end = std::uint64_t{begin} + code_bytes + (bits + 7) / 8, end = data_end + (ends_part ? kPayloadPadding : 0);
    if (table[b + 1] != end)
      return Where(l.block_table_offset + 4ull * (b + 1), "block " + std::to_string(b) + " ends at " + std::to_string(table[b + 1]) + ", its width codes say " + std::to_string(end));
    for (std::uint64_t i = data_end; i < end; ++i)
      if (payload[i] != 0) return Where(i, "padding after streaming part " + std::to_string(part) + " is not zero");
  }
  if (part + 1 == l.part_count)
    for (std::uint64_t i = payload_size - kPayloadPadding; i < payload_size; ++i)
      if (payload[i] != 0) return Where(i, "padding is not zero");
  return {};
}

std::uint32_t ResidentPartCrc(const std::uint8_t* payload, std::uint32_t payload_size, const ResidentLayout& l, std::uint32_t part) {
  const auto* table = reinterpret_cast<const std::uint32_t*>(payload + l.block_table_offset);
  const std::uint32_t begin = table[PartFirstBlock(l, part)];
  const std::uint32_t end = part + 1 == l.part_count ? payload_size : table[PartFirstBlock(l, part + 1)];
  return Crc32(payload + begin, end - begin);
}

std::uint32_t ResidentCoarseCrc(const std::uint8_t* file, std::uint32_t payload_offset, const ResidentLayout& l) {
  const std::size_t field = payload_offset + offsetof(ResidentHeader, coarse_crc);
  const std::uint8_t zero[4] = {};
  std::uint32_t crc = Crc32(file + 32, field - 32);
  crc = Crc32(zero, 4, crc);
  return Crc32(file + field + 4, payload_offset + l.blocks_offset - (field + 4), crc);
}

void ReadResidentSignal(const ResidentLayout& l, const std::uint8_t* payload, int n, int a, std::int32_t* q) {
  const auto* records = reinterpret_cast<const ResidentSignal*>(payload + l.signal_offset);
  const auto* table = reinterpret_cast<const std::uint32_t*>(payload + l.block_table_offset);
  const std::uint8_t* keys = payload + l.key_offset;
  auto key = [&](int s, std::uint32_t k) {
    return static_cast<std::int64_t>(ReadUnsignedBits(keys, std::uint64_t{k} * l.key_row_bits + records[s].key_bit, records[s].key_width));
  };
  const ResidentSignal& r = records[a];
  q[0] = static_cast<std::int32_t>(r.key_minimum + key(a, 0));
  // The residuals of signals 0..a of one block (a's references come before it).
  std::vector<std::int32_t> residual(static_cast<std::size_t>(a + 1) * l.block_frames);
  for (std::uint32_t b = 0; b < l.block_count; ++b) {
    const std::uint8_t* block = payload + table[b];
    const int first = ResidentKeyFrame(static_cast<int>(b), n, static_cast<int>(l.block_frames));
    const int len = ResidentBlockLength(l, static_cast<int>(b), n);
    std::uint64_t bit = std::uint64_t{WidthCodeBytes(l.signals)} * 8;
    for (int s = 0; s <= a; ++s) {
      const int width = records[s].width_base + WidthCode(block, s);
      for (int j = 1; j < len; ++j) {
        std::int32_t e = ReadSignedBits(block, bit + std::uint64_t(j - 1) * width, width);
        if (records[s].reference) e += ResidualPrediction(records[s].weight, residual[std::size_t(s - records[s].reference) * l.block_frames + j]);
        residual[std::size_t(s) * l.block_frames + j] = e;
      }
      bit += static_cast<std::uint64_t>(width) * (len - 1);
    }
    const std::int64_t k0 = key(a, b), k1 = key(a, b + 1);
    for (int j = 1; j < len; ++j)
      q[first + j] = static_cast<std::int32_t>(r.key_minimum + k0 + ResidentPrediction(k1 - k0, j, len) + residual[std::size_t(a) * l.block_frames + j]);
    q[first + len] = static_cast<std::int32_t>(r.key_minimum + k1);
  }
}

}  // namespace wavanim::wclip
