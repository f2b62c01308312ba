// The viewer session as the page sees it (embind): the class `Session`, its
// JSON answers as strings and its float arrays as Float32Array views of the
// module's memory (valid until the next call; the page copies what it keeps).
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include "viewer_session.h"

namespace {

using wavanim::web::ViewerSession;

emscripten::val View(const std::vector<float>& v) { return emscripten::val(emscripten::typed_memory_view(v.size(), v.data())); }

emscripten::val SourcePositions(ViewerSession& s, int id, double time) { return View(s.SourcePositions(id, time)); }
emscripten::val CompressedPositions(ViewerSession& s, int id, double time, int lod) { return View(s.CompressedPositions(id, time, lod)); }
emscripten::val JointErrors(ViewerSession& s, int id, double time, int lod) { return View(s.JointErrors(id, time, lod)); }
emscripten::val Blend(ViewerSession& s, int a, int b, double ta, double tb, double weight, int mask) {
  return View(s.Blend(a, b, ta, tb, weight, mask));
}
emscripten::val CrowdPositions(ViewerSession& s) { return View(s.CrowdPositions()); }
emscripten::val PoserPositions(ViewerSession& s) { return View(s.PoserPositions()); }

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
      .function("crowd", &ViewerSession::Crowd)
      .function("crowdPositions", &CrowdPositions)
      .function("timeSampling", &ViewerSession::TimeSampling)
      .function("loadPrior", &ViewerSession::LoadPrior)
      .function("startPoser", &ViewerSession::StartPoser)
      .function("solve", &ViewerSession::Solve)
      .function("poserPositions", &PoserPositions)
      .function("resetPoser", &ViewerSession::ResetPoser);
}
