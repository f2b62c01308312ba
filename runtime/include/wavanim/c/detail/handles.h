// Not part of the C API: what its opaque handles hold, and the error
// reporting shared by wavanim's own C wrappers (the runtime's and the
// poser's). C++ only.
#pragma once

#include <exception>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "wavanim/c/wavanim.h"
#include "wavanim/runtime/root_motion.h"
#include "wavanim/runtime/sampling_job.h"
#include "wavanim/runtime/skeleton.h"
#include "wavanim/runtime/wavelet_clip.h"

struct wavanim_clip {
  wavanim::WaveletClipFile file;
};
struct wavanim_skeleton {
  std::shared_ptr<wavanim::Skeleton> skeleton;
  std::vector<wavanim::Transform> rest;  // its rest pose, for blending
};
struct wavanim_context {
  wavanim::SamplingContext context;
};
struct wavanim_root_motion {
  wavanim::RootMotionTrack track;
  wavanim::SamplingContext context;
};

namespace wavanim::c_api {

// Records `message` as this thread's last error and returns `status`.
wavanim_status Fail(wavanim_status status, const std::string& message);
// Clears this thread's last error.
void Succeed();

// Runs `body` (which returns a wavanim_status), turning any exception into
// WAVANIM_ERROR_INTERNAL (or `on_error` for wavanim's own errors) with its message.
template <typename Body>
wavanim_status Guard(wavanim_status on_error, Body&& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return Fail(WAVANIM_ERROR_INTERNAL, "out of memory");
  } catch (const std::exception& e) {
    return Fail(on_error, e.what());
  } catch (...) {
    return Fail(WAVANIM_ERROR_INTERNAL, "unknown exception");
  }
}

}  // namespace wavanim::c_api
