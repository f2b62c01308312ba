// wavanim-resident-study: the bytes of the resident layouts docs/runtime.md
// compares (#resident-layout), for clips baked without wavelet levels.
//
//   wavanim-resident-study CLIP.wclip...
//
// For each layout, the coefficient bytes summed over the clips (tables and
// headers left out: they are the same for every layout): per-block ranges of
// the samples (ACL's segments) and keys every K frames with linearly
// predicted residuals per block (K = 4, 8, 16), both as bit counts, widths
// per signal and block as 4-bit codes; then the keys and blocks of the
// resident form as ResidentClipBuilder writes it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "wavanim/runtime/resident_clip_builder.h"
#include "wavanim/runtime/resident_payload.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace {

using namespace wavanim;

struct alignas(16) Block { std::byte bytes[16]; };

struct Signals {
  int n = 0;
  std::vector<std::vector<std::int32_t>> q;
};

// Bits of the per-block ranges of the samples: blocks of K, each an offset from its minimum (stored at the key width).
double RangeBits(const Signals& s, int K) {
  double bits = 0;
  for (const auto& q : s.q) {
    const auto [lo, hi] = std::minmax_element(q.begin(), q.end());
    const int full = wclip::UnsignedBitWidth(std::int64_t{*hi} - *lo);
    for (int b = 0; b < s.n; b += K) {
      const int e = std::min(s.n, b + K);
      const auto [l, h] = std::minmax_element(q.begin() + b, q.begin() + e);
      bits += 4 + full + wclip::UnsignedBitWidth(std::int64_t{*h} - *l) * (e - b);
    }
  }
  return bits;
}

// Residuals r[t] of each signal against the line between its keys every K frames (0 at the keys).
std::vector<std::vector<std::int32_t>> Residuals(const Signals& s, int K) {
  std::vector<std::vector<std::int32_t>> r(s.q.size(), std::vector<std::int32_t>(s.n, 0));
  for (std::size_t a = 0; a < s.q.size(); ++a)
    for (int first = 0; first + 1 < s.n; first += K) {
      const int len = std::min(K, s.n - 1 - first);
      const std::int64_t k0 = s.q[a][first], d = std::int64_t{s.q[a][first + len]} - k0;
      for (int j = 1; j < len; ++j) r[a][first + j] = static_cast<std::int32_t>(s.q[a][first + j] - (k0 + wclip::ResidentPrediction(d, j, len)));
    }
  return r;
}

double ResidualBits(const std::vector<std::int32_t>& r, int n, int K) {
  double bits = 0;
  for (int first = 0; first + 1 < n; first += K) {
    const int len = std::min(K, n - 1 - first);
    std::int64_t lo = 0, hi = 0;
    for (int j = 1; j < len; ++j) lo = std::min<std::int64_t>(lo, r[first + j]), hi = std::max<std::int64_t>(hi, r[first + j]);
    bits += 4 + wclip::SignedBitWidth(lo, hi) * (len - 1);
  }
  return bits;
}

double KeyBits(const Signals& s, int K) {
  double bits = 0;
  const int keys = wclip::ResidentKeyCount(s.n, K);
  for (const auto& q : s.q) {
    std::int64_t lo = q[0], hi = q[0];
    for (int k = 0; k < keys; ++k) lo = std::min<std::int64_t>(lo, q[wclip::ResidentKeyFrame(k, s.n, K)]), hi = std::max<std::int64_t>(hi, q[wclip::ResidentKeyFrame(k, s.n, K)]);
    bits += wclip::UnsignedBitWidth(hi - lo) * keys;
  }
  return bits;
}

double KeyedBits(const Signals& s, int K) {
  double bits = KeyBits(s, K);
  for (const auto& r : Residuals(s, K)) bits += ResidualBits(r, s.n, K);
  return bits;
}

// The resident form as the runtime's builder writes it: keys and blocks
// (width codes, residuals predicted from earlier signals, byte rounding,
// streaming-part padding).
double ResidentBytes(const WaveletClip& packed) {
  ResidentClipBuilder builder;
  if (std::string e = builder.Prepare(packed); !e.empty()) {
    std::fprintf(stderr, "%s\n", e.c_str());
    std::exit(1);
  }
  std::vector<Block> storage((builder.size() + 15) / 16);
  builder.Write({reinterpret_cast<std::byte*>(storage.data()), builder.size()});
  WaveletClip clip;
  if (std::string e = WaveletClip::Load({reinterpret_cast<const std::byte*>(storage.data()), builder.size()}, &clip); !e.empty()) std::exit(1);
  const wclip::ResidentLayout& l = clip.resident_layout();
  const auto* table = reinterpret_cast<const std::uint32_t*>(clip.payload() + l.block_table_offset);
  return static_cast<double>(l.key_bytes) + (table[l.block_count] - table[0]);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: wavanim-resident-study CLIP.wclip... (clips baked with 0 wavelet levels)\n");
    return 2;
  }
  double range8 = 0, range16 = 0, keyed4 = 0, keyed8 = 0, keyed16 = 0, predicted8 = 0, planes = 0;
  for (int i = 1; i < argc; ++i) {
    WaveletClipFile packed;
    if (std::string e = packed.Open(argv[i], WaveletClipFile::Expansion::kPacked); !e.empty()) {
      std::fprintf(stderr, "%s\n", e.c_str());
      return 1;
    }
    const WaveletClip& clip = packed.clip();
    if (clip.levels() != 0) {
      std::fprintf(stderr, "%s: %d wavelet levels; bake with --levels 0\n", argv[i], clip.levels());
      return 1;
    }
    Signals s;
    s.n = clip.frame_count();
    for (std::size_t a = 0; a < clip.animated_count(); ++a) {
      s.q.emplace_back(s.n);
      clip.ReadQuantised(static_cast<int>(a), s.q.back().data());
    }
    if (!clip.resident()) planes += static_cast<double>(clip.planes().payload_size);
    range8 += RangeBits(s, 8) / 8, range16 += RangeBits(s, 16) / 8;
    keyed4 += KeyedBits(s, 4) / 8, keyed8 += KeyedBits(s, 8) / 8, keyed16 += KeyedBits(s, 16) / 8;
    predicted8 += ResidentBytes(clip);
  }
  std::printf("| layout | coefficient bytes |\n|---|---|\n");
  if (planes > 0) std::printf("| coefficient planes (packed, 8/16/32-bit lanes) | %.0f |\n", planes);
  std::printf("| per-block ranges of the samples, blocks of 8 | %.0f |\n| per-block ranges, blocks of 16 | %.0f |\n", range8, range16);
  std::printf("| keys every 4 + linear residuals | %.0f |\n| keys every 8 + linear residuals | %.0f |\n| keys every 16 + linear residuals | %.0f |\n", keyed4, keyed8, keyed16);
  std::printf("| the resident form as built: keys every 8, residuals predicted from an earlier signal's | %.0f |\n", predicted8);
  return 0;
}
