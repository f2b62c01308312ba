// Evicts one clip's per-clip data from every cache level, the protocol of
// ACL's decompression benchmark (the compressed data cold, the decoder not):
// the asset's bytes and its base pose (per-clip data too, as ACL's clips
// hold their constant tracks). Shared by wavanim-bench and
// wavanim-sample-timing.
#pragma once

#include <cstddef>

#if defined(__x86_64__) || defined(_M_X64)
#include <immintrin.h>
#endif

#include "wavanim/runtime/clip_base_pose.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim::bench {

// True when the machine can flush lines (x86-64: clflush); elsewhere
// FlushClip does nothing and the caller must evict some other way.
inline constexpr bool kCanFlushLines =
#if defined(__x86_64__) || defined(_M_X64)
    true;
#else
    false;
#endif

inline void FlushClip(const WaveletClip& clip, const ClipBasePose& base) {
#if defined(__x86_64__) || defined(_M_X64)
  auto flush = [](const void* p, std::size_t size) {
    for (std::size_t k = 0; k < size; k += 64) _mm_clflush(static_cast<const char*>(p) + k);
  };
  flush(&clip.header(), clip.size_bytes());
  flush(base.static_joints().data(), base.static_joints().size_bytes());
  flush(base.static_transforms().data(), base.static_transforms().size_bytes());
  flush(base.animated_joints().data(), base.animated_joints().size_bytes());
  flush(base.animated_rotation_sources().data(), base.animated_rotation_sources().size_bytes());
  flush(base.slots().data(), base.slots().size_bytes());
  flush(base.signal_slots().data(), base.signal_slots().size_bytes());
  flush(base.slot_begin().data(), base.slot_begin().size_bytes());
  _mm_mfence();
#else
  (void)clip, (void)base;
#endif
}

}  // namespace wavanim::bench
