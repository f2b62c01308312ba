// Writes the resident form of a clip (resident_payload.h,
// docs/format.md#resident) from its packed form: the same header fields,
// tables, quantised samples and skeleton section; the animated table and the
// coefficient planes replaced by signal records, keys and residual blocks. Lossless: the resident clip decodes to the same
// integers, so it has the packed clip's error. One writer for the baker
// (`--coding resident`, the default) and for loading a compact file
// (WaveletClipFile), so both give the same bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "wavanim/runtime/resident_payload.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim {

class ResidentClipBuilder {
 public:
  struct Options {
    // Predict each signal's residuals from the earlier signal (and weight)
    // that makes them smallest: 13 % fewer residual bytes on the ACL clips,
    // O(signals x 63 x frames) to choose (a search that writes hundreds of
    // candidates turns it off and writes its kept asset with it).
    bool predict_residuals = true;
  };
  // Plans the resident form of `packed` (a loaded packed clip with 0 wavelet
  // levels; it must stay alive until Write). Empty on success, else why not.
  std::string Prepare(const WaveletClip& packed, const Options& options);
  std::string Prepare(const WaveletClip& packed) { return Prepare(packed, Options()); }
  std::size_t size() const { return total_size_; }
  // Writes the clip into `out` (size() bytes, 16-byte aligned), sealed:
  // WaveletClip::Load accepts it.
  void Write(std::span<std::byte> out) const;

 private:
  const WaveletClip* packed_ = nullptr;
  wclip::Header header_{};
  wclip::ResidentLayout layout_;
  std::vector<wclip::ResidentSignal> signals_;
  Options options_;
  std::vector<std::vector<std::int32_t>> q_;   // per signal, its samples
  std::vector<std::vector<std::int32_t>> stored_;  // per signal and frame: the residual as stored (less its prediction)
  std::vector<std::uint8_t> codes_;            // per block, per signal: width code
  std::vector<std::uint32_t> block_offset_;    // block table
  std::uint32_t payload_size_ = 0;
  std::uint32_t annotation_size_ = 0;
  std::size_t total_size_ = 0;
};

// The resident bytes of a packed clip, in a byte string (the baker's form of
// the call). Empty on success, else why not.
std::string BuildResidentClip(const WaveletClip& packed, std::string* out, const ResidentClipBuilder::Options& options = {});

}  // namespace wavanim
