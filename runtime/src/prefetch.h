// Cache prefetch hints for the samplers (internal to the runtime).
#pragma once

#include <cstddef>

namespace wavanim::detail {

inline void Prefetch(const void* p) {
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

// Prefetches every cache line of [p, p + bytes).
inline void PrefetchRange(const void* p, std::size_t bytes) {
  const auto* c = static_cast<const char*>(p);
  for (std::size_t b = 0; b < bytes; b += 64) Prefetch(c + b);
}

}  // namespace wavanim::detail
