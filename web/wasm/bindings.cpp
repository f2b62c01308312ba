// The viewer session as the page sees it (embind): the class `Session`, its
// JSON answers as strings and its float arrays as typed-array views of the
// module's memory (valid until the next call; the page copies what it
// keeps). An array call that fails returns an empty array and leaves its
// message in lastError(): no C++ exception crosses into JavaScript.
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <exception>
#include <string>

#include "viewer_session.h"

namespace {

using wavanim::web::ViewerSession;

std::string last_error;

template <typename T>
emscripten::val View(const std::vector<T>& v) {
  return emscripten::val(emscripten::typed_memory_view(v.size(), v.data()));
}

// Runs `get` (returning a vector of T); on an exception an empty array of T and the message in last_error.
template <typename T, typename Get>
emscripten::val Guarded(Get get) {
  static const std::vector<T> empty;
  try {
    last_error.clear();
    return View(get());
  } catch (const std::exception& e) {
    last_error = e.what();
    return View(empty);
  }
}

emscripten::val SourcePositions(ViewerSession& s, int id, double time) {
  return Guarded<float>([&]() -> const std::vector<float>& { return s.SourcePositions(id, time); });
}
emscripten::val CompressedPositions(ViewerSession& s, int id, double time, int lod) {
  return Guarded<float>([&]() -> const std::vector<float>& { return s.CompressedPositions(id, time, lod); });
}
emscripten::val JointErrors(ViewerSession& s, int id, double time, int lod) {
  return Guarded<float>([&]() -> const std::vector<float>& { return s.JointErrors(id, time, lod); });
}
emscripten::val Blend(ViewerSession& s, int a, int b, double ta, double tb, double weight, int mask) {
  return Guarded<float>([&]() -> const std::vector<float>& { return s.Blend(a, b, ta, tb, weight, mask); });
}
emscripten::val MeshTriangles(ViewerSession& s, int id, int mesh) {
  return Guarded<std::uint32_t>([&]() -> const std::vector<std::uint32_t>& { return s.MeshTriangles(id, mesh); });
}
emscripten::val SkinnedVertices(ViewerSession& s, int mesh_id, int mesh, int motion_id, double time) {
  return Guarded<float>([&]() -> const std::vector<float>& { return s.SkinnedVertices(mesh_id, mesh, motion_id, time); });
}
emscripten::val CrowdPositions(ViewerSession& s) {
  const std::span<const float> p = s.CrowdPositions();
  return emscripten::val(emscripten::typed_memory_view(p.size(), p.data()));
}
emscripten::val PoserPositions(ViewerSession& s) { return View(s.PoserPositions()); }
std::string LastError(ViewerSession&) { return last_error; }

}  // namespace

EMSCRIPTEN_BINDINGS(wavanim_viewer) {
  emscripten::class_<ViewerSession>("Session")
      .constructor<>()
      .function("open", &ViewerSession::Open)
      .function("sourcePositions", &SourcePositions)
      .function("bake", &ViewerSession::Bake)
      .function("pair", &ViewerSession::Pair)
      .function("compressedPositions", &CompressedPositions)
      .function("jointErrors", &JointErrors)
      .function("blend", &Blend)
      .function("meshes", &ViewerSession::Meshes)
      .function("meshTriangles", &MeshTriangles)
      .function("skinnedVertices", &SkinnedVertices)
      .function("crowd", &ViewerSession::Crowd)
      .function("crowdPositions", &CrowdPositions)
      .function("timeSampling", &ViewerSession::TimeSampling)
      .function("loadPrior", &ViewerSession::LoadPrior)
      .function("startPoser", &ViewerSession::StartPoser)
      .function("solve", &ViewerSession::Solve)
      .function("poserPositions", &PoserPositions)
      .function("resetPoser", &ViewerSession::ResetPoser)
      .function("lastError", &LastError);
}
