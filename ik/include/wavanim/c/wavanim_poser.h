/* The MAP poser as a C99 API (docs/poser.md#c-api; library wavanim::ik): a
 * pose prior, a poser on a skeleton, constraints, and the solve. Errors as in
 * wavanim/c/wavanim.h (wavanim_last_error). */
#ifndef WAVANIM_C_WAVANIM_POSER_H
#define WAVANIM_C_WAVANIM_POSER_H

#include "wavanim/c/wavanim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wavanim_prior wavanim_prior;
typedef struct wavanim_poser wavanim_poser;

typedef enum wavanim_constraint_type {
  WAVANIM_CONSTRAINT_POINT = 0, /* the joint's point reaches target (model space, metres) */
  WAVANIM_CONSTRAINT_FIXED = 1  /* the joint's point stays at target: a pin, with its own weight */
} wavanim_constraint_type;

typedef struct wavanim_constraint {
  int type;          /* wavanim_constraint_type */
  int joint;
  float offset[3];   /* the point in the joint's frame (0: the joint itself) */
  float target[3];
  float weight;      /* multiplies the type's weight; 1 by default */
} wavanim_constraint;

/* A .wprior asset (wavanim train-prior). */
wavanim_status wavanim_prior_load_file(const char* path, wavanim_prior** out);
void wavanim_prior_destroy(wavanim_prior* prior);

/* A poser for `skeleton` with `prior` (NULL: plain IK); WAVANIM_ERROR_MISMATCH when the prior's
 * joints are not the skeleton's. The skeleton and prior may be destroyed after. */
wavanim_status wavanim_poser_create(const wavanim_skeleton* skeleton, const wavanim_prior* prior, wavanim_poser** out);
void wavanim_poser_destroy(wavanim_poser* poser);
wavanim_status wavanim_poser_set_constraints(wavanim_poser* poser, const wavanim_constraint* constraints, size_t count);
/* The cold solve from `current` (one value per skeleton channel: wavanim_skeleton_channel_count),
 * over `starts` component-mean starts (3 is the C++ API's default; 1 is quickest) with the prior
 * weight `prior_weight` (100 by default; 0: IK alone). Writes the solution's channel values into
 * `out` and the largest miss of a point or fixed constraint, in millimetres, into `max_miss_mm`
 * (may be NULL). */
wavanim_status wavanim_poser_solve(wavanim_poser* poser, const float* current, float* out, size_t channel_count, int starts,
                                   double prior_weight, double* max_miss_mm);

#ifdef __cplusplus
}
#endif

#endif /* WAVANIM_C_WAVANIM_POSER_H */
