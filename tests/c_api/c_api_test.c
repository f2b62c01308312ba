/* The C API (wavanim/c/wavanim.h, wavanim/c/wavanim_poser.h) from C99:
 *   c_api_test CLIP.wclip PRIOR.wprior
 * CLIP baked with --root-motion planar --foot-markers from the demo walk,
 * PRIOR trained on the same walk. Every call is checked; exits 0 only if all
 * hold. Run under AddressSanitizer by scripts/test.sh. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wavanim/c/wavanim.h"
#include "wavanim/c/wavanim_poser.h"

static int failures = 0;
#define CHECK(cond)                                                                   \
  do {                                                                                \
    if (!(cond)) {                                                                    \
      fprintf(stderr, "%s:%d: failed: %s (%s)\n", __FILE__, __LINE__, #cond, wavanim_last_error()); \
      ++failures;                                                                     \
    }                                                                                 \
  } while (0)

static float distance3(const float* a, const float* b) {
  return sqrtf((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

int main(int argc, char** argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: c_api_test CLIP.wclip PRIOR.wprior\n");
    return 2;
  }
  wavanim_clip* clip = NULL;
  wavanim_skeleton* skeleton = NULL;
  wavanim_context* context = NULL;
  wavanim_root_motion* root = NULL;

  /* Errors: a missing file, garbage bytes, NULL arguments. */
  CHECK(wavanim_clip_load_file("/nonexistent/walk.wclip", &clip) == WAVANIM_ERROR_FILE && clip == NULL);
  CHECK(strstr(wavanim_last_error(), "/nonexistent/walk.wclip") != NULL);
  {
    static const char garbage[256] = "WCLP this is not a clip";
    CHECK(wavanim_clip_load_memory(garbage, sizeof garbage, &clip) == WAVANIM_ERROR_FORMAT && clip == NULL);
    CHECK(strlen(wavanim_last_error()) > 0);
  }
  CHECK(wavanim_clip_load_file(NULL, &clip) == WAVANIM_ERROR_ARGUMENT);

  /* Load, skeleton, bind. */
  CHECK(wavanim_clip_load_file(argv[1], &clip) == WAVANIM_OK);
  if (!clip) return 1;
  CHECK(strcmp(wavanim_last_error(), "") == 0);
  CHECK(wavanim_skeleton_from_clip(clip, &skeleton) == WAVANIM_OK);
  if (!skeleton) return 1;
  const int joints = wavanim_clip_joint_count(clip);
  CHECK(joints == wavanim_skeleton_joint_count(skeleton) && joints > 10);
  CHECK(wavanim_clip_check_skeleton(clip, skeleton) == WAVANIM_OK);
  CHECK(wavanim_clip_duration(clip) > 0.5f && wavanim_clip_frame_count(clip) > 1 && wavanim_clip_sample_rate(clip) > 0.0f);
  const int hand = wavanim_skeleton_find_joint(skeleton, "RightHand");
  CHECK(hand > 0 && strcmp(wavanim_skeleton_joint_name(skeleton, hand), "RightHand") == 0);
  CHECK(wavanim_skeleton_joint_parent(skeleton, 0) == -1 && wavanim_skeleton_joint_parent(skeleton, hand) >= 0);
  CHECK(wavanim_skeleton_joint_name(skeleton, joints) == NULL);

  wavanim_transform* a = calloc((size_t)joints, sizeof *a);
  wavanim_transform* b = calloc((size_t)joints, sizeof *b);
  wavanim_transform* blended = calloc((size_t)joints, sizeof *blended);
  float* model = calloc((size_t)joints * 16, sizeof *model);
  float* model_b = calloc((size_t)joints * 16, sizeof *model_b);
  float* skin = calloc((size_t)joints * 16, sizeof *skin);
  float* identity = calloc((size_t)joints * 16, sizeof *identity);
  int* skin_joints = calloc((size_t)joints, sizeof *skin_joints);

  /* Sampling: finite unit quaternions; a short output array is refused. */
  CHECK(wavanim_context_create(clip, &context) == WAVANIM_OK);
  CHECK(wavanim_sample(clip, skeleton, context, 0.3f, 1, a, (size_t)joints) == WAVANIM_OK);
  CHECK(wavanim_sample(clip, skeleton, context, 0.3f, 1, a, (size_t)joints - 1) == WAVANIM_ERROR_ARGUMENT);
  for (int j = 0; j < joints; ++j) {
    const float* q = a[j].rotation;
    CHECK(fabsf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] - 1.0f) < 1e-4f);
  }
  CHECK(wavanim_sample(clip, skeleton, context, 0.6f, 1, b, (size_t)joints) == WAVANIM_OK);

  /* Blending: a pose with itself is itself; weight 0 on one layer gives the other. */
  {
    const wavanim_transform* same[2] = {a, a};
    const float halves[2] = {0.5f, 0.5f};
    CHECK(wavanim_blend(skeleton, same, halves, NULL, 2, blended, (size_t)joints) == WAVANIM_OK);
    for (int j = 0; j < joints; ++j) CHECK(distance3(blended[j].translation, a[j].translation) < 1e-6f);
    const wavanim_transform* two[2] = {a, b};
    const float only_b[2] = {0.0f, 1.0f};
    CHECK(wavanim_blend(skeleton, two, only_b, NULL, 2, blended, (size_t)joints) == WAVANIM_OK);
    for (int j = 0; j < joints; ++j) CHECK(fabsf(fabsf(blended[j].rotation[3]) - fabsf(b[j].rotation[3])) < 1e-5f);
    CHECK(wavanim_blend(skeleton, two, only_b, NULL, 0, blended, (size_t)joints) == WAVANIM_ERROR_ARGUMENT);
  }

  /* Model space and skinning: the identity inverse bind gives the model matrices. */
  CHECK(wavanim_local_to_model(skeleton, a, model, (size_t)joints) == WAVANIM_OK);
  for (int j = 0; j < joints; ++j) {
    skin_joints[j] = j;
    for (int k = 0; k < 4; ++k) identity[16 * j + 5 * k] = 1.0f;
  }
  CHECK(wavanim_skinning_matrices(model, (size_t)joints, skin_joints, identity, skin, (size_t)joints) == WAVANIM_OK);
  CHECK(memcmp(skin, model, (size_t)joints * 16 * sizeof(float)) == 0);
  skin_joints[0] = joints;
  CHECK(wavanim_skinning_matrices(model, (size_t)joints, skin_joints, identity, skin, 1) == WAVANIM_ERROR_ARGUMENT);
  /* The hand sits at its parent's matrix times its local translation. */
  {
    const int parent = wavanim_skeleton_joint_parent(skeleton, hand);
    const float* p = model + 16 * parent;
    const float* t = a[hand].translation;
    float expected[3];
    for (int r = 0; r < 3; ++r) expected[r] = p[r] * t[0] + p[4 + r] * t[1] + p[8 + r] * t[2] + p[12 + r];
    CHECK(distance3(expected, model + 16 * hand + 12) < 1e-5f);
  }

  /* Root motion: the loop moves the character; backward moves it as far; each half moves it. */
  CHECK(wavanim_root_motion_create(clip, &root) == WAVANIM_OK);
  if (root) {
    const float d = wavanim_clip_duration(clip);
    wavanim_transform whole, half1, half2, back;
    CHECK(wavanim_root_motion_delta(root, 0.0f, d, 1, &whole) == WAVANIM_OK);
    CHECK(sqrtf(whole.translation[0] * whole.translation[0] + whole.translation[2] * whole.translation[2]) > 0.5f);
    CHECK(wavanim_root_motion_delta(root, 0.0f, 0.5f * d, 1, &half1) == WAVANIM_OK);
    CHECK(wavanim_root_motion_delta(root, 0.5f * d, d, 1, &half2) == WAVANIM_OK);
    CHECK(wavanim_root_motion_delta(root, d, 0.0f, 1, &back) == WAVANIM_OK);
    CHECK(fabsf(distance3(whole.translation, (float[3]){0, 0, 0}) - distance3(back.translation, (float[3]){0, 0, 0})) < 1e-4f);
    CHECK(distance3(half1.translation, (float[3]){0, 0, 0}) > 0.1f && distance3(half2.translation, (float[3]){0, 0, 0}) > 0.1f);
  }

  /* Events: the two of make_inputs.sh (and any foot markers), crossed over a loop. */
  {
    const int events = wavanim_clip_event_count(clip);
    wavanim_event e;
    int footsteps = 0;
    CHECK(events >= 2);
    for (int i = 0; i < events; ++i) {
      CHECK(wavanim_clip_event(clip, i, &e) == WAVANIM_OK);
      CHECK(e.name_length > 0 && e.time >= 0.0f);
      if (e.name_length == 8 && memcmp(e.name, "footstep", 8) == 0) {
        ++footsteps;
        CHECK(e.kind == WAVANIM_EVENT && fabsf(e.time - 0.5f) < 1e-6f);
      }
    }
    CHECK(footsteps == 1);
    CHECK(wavanim_clip_event(clip, events, &e) == WAVANIM_ERROR_ARGUMENT);
    wavanim_event crossed[8];
    const float d = wavanim_clip_duration(clip);
    CHECK(wavanim_events_crossed(clip, 0.0f, 2.0f * d, 1, crossed, 8) >= 2 * events - 1);
    int in_window = 0;
    for (int i = 0; i < events; ++i) {
      CHECK(wavanim_clip_event(clip, i, &e) == WAVANIM_OK);
      in_window += e.time > 0.4f && e.time <= 0.6f;
    }
    const int crossed_forward = wavanim_events_crossed(clip, 0.4f, 0.6f, 0, crossed, 8);
    CHECK(crossed_forward == in_window && in_window >= 1);
    int named = 0;
    for (int i = 0; i < crossed_forward && i < 8; ++i) named += crossed[i].name_length == 8 && memcmp(crossed[i].name, "footstep", 8) == 0;
    CHECK(named == 1);
    CHECK(wavanim_events_crossed(NULL, 0.0f, 1.0f, 1, crossed, 8) == -1);
  }

  /* The poser: from the rest pose to the clip's pose at 0.3 s by its hand and feet (a pose the
   * prior's limits hold; the arms of the rest T-pose are outside them). */
  {
    wavanim_prior* prior = NULL;
    wavanim_poser* poser = NULL;
    CHECK(wavanim_prior_load_file("/nonexistent.wprior", &prior) == WAVANIM_ERROR_FORMAT && prior == NULL);
    CHECK(wavanim_prior_load_file(argv[2], &prior) == WAVANIM_OK);
    CHECK(wavanim_poser_create(skeleton, prior, &poser) == WAVANIM_OK);
    if (poser) {
      const int channels = wavanim_skeleton_channel_count(skeleton);
      float* current = calloc((size_t)channels, sizeof *current);
      float* solved = calloc((size_t)channels, sizeof *solved);
      wavanim_transform* pose = calloc((size_t)joints, sizeof *pose);
      CHECK(wavanim_local_to_model(skeleton, a, model, (size_t)joints) == WAVANIM_OK);
      const int left_foot = wavanim_skeleton_find_joint(skeleton, "LeftFoot"), right_foot = wavanim_skeleton_find_joint(skeleton, "RightFoot");
      wavanim_constraint c[3];
      memset(c, 0, sizeof c);
      c[0].type = WAVANIM_CONSTRAINT_POINT;
      c[0].joint = hand;
      for (int r = 0; r < 3; ++r) c[0].target[r] = model[16 * hand + 12 + r];
      c[0].weight = 1.0f;
      for (int k = 1; k < 3; ++k) {
        const int foot = k == 1 ? left_foot : right_foot;
        c[k].type = WAVANIM_CONSTRAINT_FIXED;
        c[k].joint = foot;
        for (int r = 0; r < 3; ++r) c[k].target[r] = model[16 * foot + 12 + r];
        c[k].weight = 1.0f;
      }
      CHECK(wavanim_poser_set_constraints(poser, c, 3) == WAVANIM_OK);
      double miss_mm = -1.0;
      CHECK(wavanim_poser_solve(poser, current, solved, (size_t)channels, 3, 0.01, &miss_mm) == WAVANIM_OK);
      CHECK(miss_mm >= 0.0 && miss_mm < 1.0);
      if (!(miss_mm < 1.0)) fprintf(stderr, "the poser missed by %.3f mm\n", miss_mm);
      CHECK(wavanim_skeleton_pose_from_channels(skeleton, solved, (size_t)channels, pose, (size_t)joints) == WAVANIM_OK);
      CHECK(wavanim_local_to_model(skeleton, pose, model_b, (size_t)joints) == WAVANIM_OK);
      CHECK(distance3(model_b + 16 * hand + 12, c[0].target) < 1e-3f);
      CHECK(distance3(model_b + 16 * left_foot + 12, c[1].target) < 1e-3f);
      CHECK(wavanim_poser_solve(poser, current, solved, (size_t)channels - 1, 3, 1.0, &miss_mm) == WAVANIM_ERROR_ARGUMENT);
      c[0].joint = 10000;
      CHECK(wavanim_poser_set_constraints(poser, c, 1) == WAVANIM_ERROR_ARGUMENT);
      CHECK(strstr(wavanim_last_error(), "joint") != NULL);
      free(current);
      free(solved);
      free(pose);
    }
    wavanim_poser_destroy(poser);
    wavanim_prior_destroy(prior);
  }

  wavanim_root_motion_destroy(root);
  wavanim_context_destroy(context);
  wavanim_skeleton_destroy(skeleton);
  wavanim_clip_destroy(clip);
  free(a);
  free(b);
  free(blended);
  free(model);
  free(model_b);
  free(skin);
  free(identity);
  free(skin_joints);
  if (failures) fprintf(stderr, "%d checks failed\n", failures);
  else printf("C API: every check passed\n");
  return failures ? 1 : 0;
}
