// The poser's C API (wavanim/c/wavanim_poser.h) over wavanim::Poser.
#include "wavanim/c/wavanim_poser.h"

#include <cmath>
#include <memory>
#include <vector>

#include "wavanim/c/detail/handles.h"
#include "wavanim/ik/poser.h"
#include "wavanim/pose_prior/prior_asset.h"

struct wavanim_prior {
  std::shared_ptr<const wavanim::PriorAsset> asset;
};
struct wavanim_poser {
  std::unique_ptr<wavanim::Poser> poser;
  int channels = 0;
};

using namespace wavanim;
using namespace wavanim::c_api;

extern "C" {

wavanim_status wavanim_prior_load_file(const char* path, wavanim_prior** out) {
  if (!path || !out) return Fail(WAVANIM_ERROR_ARGUMENT, "path or out is NULL");
  *out = nullptr;
  return Guard(WAVANIM_ERROR_FORMAT, [&] {
    auto p = std::make_unique<wavanim_prior>();
    p->asset = std::make_shared<const PriorAsset>(ReadPriorAssetFile(path));
    *out = p.release();
    Succeed();
    return WAVANIM_OK;
  });
}

void wavanim_prior_destroy(wavanim_prior* prior) { delete prior; }

wavanim_status wavanim_poser_create(const wavanim_skeleton* skeleton, const wavanim_prior* prior, wavanim_poser** out) {
  if (!skeleton || !out) return Fail(WAVANIM_ERROR_ARGUMENT, "skeleton or out is NULL");
  *out = nullptr;
  return Guard(WAVANIM_ERROR_MISMATCH, [&] {
    auto p = std::make_unique<wavanim_poser>();
    p->poser = std::make_unique<Poser>(skeleton->skeleton, prior ? prior->asset : nullptr);
    p->channels = skeleton->skeleton->channel_count();
    *out = p.release();
    Succeed();
    return WAVANIM_OK;
  });
}

void wavanim_poser_destroy(wavanim_poser* poser) { delete poser; }

wavanim_status wavanim_poser_set_constraints(wavanim_poser* poser, const wavanim_constraint* constraints, size_t count) {
  if (!poser || (!constraints && count)) return Fail(WAVANIM_ERROR_ARGUMENT, "poser or constraints is NULL");
  return Guard(WAVANIM_ERROR_ARGUMENT, [&] {
    std::vector<Constraint> list;
    for (std::size_t i = 0; i < count; ++i) {
      const wavanim_constraint& c = constraints[i];
      if (c.type != WAVANIM_CONSTRAINT_POINT && c.type != WAVANIM_CONSTRAINT_FIXED)
        return Fail(WAVANIM_ERROR_ARGUMENT, "constraint " + std::to_string(i) + ": unknown type " + std::to_string(c.type));
      Constraint k;
      k.type = c.type == WAVANIM_CONSTRAINT_FIXED ? ConstraintType::kFixed : ConstraintType::kPoint;
      k.a.joint = c.joint;
      k.a.offset = {c.offset[0], c.offset[1], c.offset[2]};
      k.target = {c.target[0], c.target[1], c.target[2]};
      k.weight = c.weight;
      list.push_back(k);
    }
    poser->poser->SetConstraints(std::move(list));  // throws naming the first invalid one
    Succeed();
    return WAVANIM_OK;
  });
}

wavanim_status wavanim_poser_solve(wavanim_poser* poser, const float* current, float* out, size_t channel_count, int starts,
                                   double prior_weight, double* max_miss_mm) {
  if (!poser || !current || !out) return Fail(WAVANIM_ERROR_ARGUMENT, "poser, current or out is NULL");
  if (channel_count != static_cast<std::size_t>(poser->channels))
    return Fail(WAVANIM_ERROR_ARGUMENT, "channel_count is " + std::to_string(channel_count) + ", the skeleton has " + std::to_string(poser->channels));
  if (starts < 1 || starts > 70) return Fail(WAVANIM_ERROR_ARGUMENT, "starts must be in [1, 70]");
  if (!(prior_weight >= 0.0) || !std::isfinite(prior_weight)) return Fail(WAVANIM_ERROR_ARGUMENT, "the prior weight must be finite and >= 0");
  return Guard(WAVANIM_ERROR_SOLVER, [&] {
    PoserOptions options;
    options.weights.prior = prior_weight;
    const PoseSolution s = poser->poser->SolveCold({current, channel_count}, options, starts);
    for (std::size_t i = 0; i < channel_count; ++i) out[i] = s.values[i];
    if (max_miss_mm) *max_miss_mm = s.max_point_residual_mm;
    Succeed();
    return WAVANIM_OK;
  });
}

}  // extern "C"
