/* The wavanim runtime as a C99 API (docs/runtime.md#c-api), for engines and
 * languages that bind C: load and validate a clip, its skeleton, sampling,
 * blending, model space, skinning matrices, root motion and events. The
 * poser's C API is wavanim/c/wavanim_poser.h (library wavanim::ik).
 *
 * Handles are opaque. Every function that can fail returns a wavanim_status;
 * on failure wavanim_last_error() holds a message naming what was wrong, for
 * the calling thread. No C++ exception crosses this boundary. Functions that
 * take a handle and arrays (sample, blend, local_to_model, skinning, root
 * motion) allocate nothing. A clip and a skeleton may be shared by threads;
 * a context belongs to one character and one thread at a time.
 *
 * Transforms: rotation as a unit quaternion (x, y, z, w), translation, scale;
 * matrices: 16 floats each, column-major (as GLM and OpenGL). Metres, seconds. */
#ifndef WAVANIM_C_WAVANIM_H
#define WAVANIM_C_WAVANIM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wavanim_status {
  WAVANIM_OK = 0,
  WAVANIM_ERROR_ARGUMENT = 1, /* a null handle or array, a count too small, a value out of range */
  WAVANIM_ERROR_FILE = 2,     /* a file cannot be opened or read */
  WAVANIM_ERROR_FORMAT = 3,   /* the bytes are not a valid asset (the message names the field) */
  WAVANIM_ERROR_MISMATCH = 4, /* a clip and a skeleton (or a prior) that do not fit together */
  WAVANIM_ERROR_SOLVER = 5,   /* the poser could not solve (the message says why) */
  WAVANIM_ERROR_INTERNAL = 6  /* out of memory, or a defect: please report it */
} wavanim_status;

typedef struct wavanim_transform {
  float rotation[4]; /* x, y, z, w */
  float translation[3];
  float scale[3];
} wavanim_transform;

typedef enum wavanim_event_kind { WAVANIM_EVENT = 0, WAVANIM_SYNC_MARKER = 1 } wavanim_event_kind;

typedef struct wavanim_event {
  float time;          /* seconds */
  const char* name;    /* not NUL-terminated: name_length bytes, valid while the clip lives */
  size_t name_length;
  int kind;            /* wavanim_event_kind */
} wavanim_event;

typedef struct wavanim_clip wavanim_clip;
typedef struct wavanim_skeleton wavanim_skeleton;
typedef struct wavanim_context wavanim_context;
typedef struct wavanim_root_motion wavanim_root_motion;

/* The message of the last failing call on this thread ("" if none). Valid until the next call. */
const char* wavanim_last_error(void);

/* Clips (.wclip, any coding; a compact file is expanded on load). */
wavanim_status wavanim_clip_load_file(const char* path, wavanim_clip** out);
wavanim_status wavanim_clip_load_memory(const void* bytes, size_t size, wavanim_clip** out);
void wavanim_clip_destroy(wavanim_clip* clip);
int wavanim_clip_joint_count(const wavanim_clip* clip);
int wavanim_clip_frame_count(const wavanim_clip* clip);
float wavanim_clip_sample_rate(const wavanim_clip* clip);
float wavanim_clip_duration(const wavanim_clip* clip);
size_t wavanim_clip_size_bytes(const wavanim_clip* clip); /* what the runtime holds */

/* Skeletons: the one embedded in a clip (baked without --strip-skeleton). */
wavanim_status wavanim_skeleton_from_clip(const wavanim_clip* clip, wavanim_skeleton** out);
void wavanim_skeleton_destroy(wavanim_skeleton* skeleton);
int wavanim_skeleton_joint_count(const wavanim_skeleton* skeleton);
int wavanim_skeleton_channel_count(const wavanim_skeleton* skeleton);
const char* wavanim_skeleton_joint_name(const wavanim_skeleton* skeleton, int joint); /* NULL out of range */
int wavanim_skeleton_joint_parent(const wavanim_skeleton* skeleton, int joint);      /* -1 root or out of range */
int wavanim_skeleton_find_joint(const wavanim_skeleton* skeleton, const char* name); /* -1 if none */
/* WAVANIM_OK when the clip plays on the skeleton (layout hash, joint count). */
wavanim_status wavanim_clip_check_skeleton(const wavanim_clip* clip, const wavanim_skeleton* skeleton);
/* The rest pose, joint_count transforms. */
wavanim_status wavanim_skeleton_rest_pose(const wavanim_skeleton* skeleton, wavanim_transform* out, size_t count);
/* The local pose of per-channel values (wavanim_skeleton_channel_count of them: the poser's output). */
wavanim_status wavanim_skeleton_pose_from_channels(const wavanim_skeleton* skeleton, const float* values, size_t value_count,
                                                   wavanim_transform* out, size_t count);

/* A sampling context: one per character and clip slot (it caches decoded frames). */
wavanim_status wavanim_context_create(const wavanim_clip* clip, wavanim_context** out);
void wavanim_context_destroy(wavanim_context* context);

/* Samples the clip at `time` seconds (loop != 0 wraps, else clamps) into joint_count local transforms. */
wavanim_status wavanim_sample(const wavanim_clip* clip, const wavanim_skeleton* skeleton, wavanim_context* context, float time,
                              int loop, wavanim_transform* out, size_t count);

/* A weighted blend of 1 to 16 poses (each `count` transforms), weights normalised (BlendingJob:
 * joints whose weights sum below 0.1 fade to the rest pose); per-joint weights are optional (NULL,
 * or an array per layer, NULL or count floats). */
wavanim_status wavanim_blend(const wavanim_skeleton* skeleton, const wavanim_transform* const* poses, const float* weights,
                             const float* const* joint_weights, size_t layer_count, wavanim_transform* out, size_t count);

/* Model-space matrices of a local pose: 16 floats per joint. */
wavanim_status wavanim_local_to_model(const wavanim_skeleton* skeleton, const wavanim_transform* local, float* model,
                                      size_t count);

/* Skinning matrices: out[i] = model[skin_joints[i]] * inverse_bind[i], 16 floats each, skin_count of them. */
wavanim_status wavanim_skinning_matrices(const float* model, size_t joint_count, const int* skin_joints, const float* inverse_bind,
                                         float* out, size_t skin_count);

/* Root motion: the track baked with --root-motion, with its own sampling context (one per character). */
wavanim_status wavanim_root_motion_create(const wavanim_clip* clip, wavanim_root_motion** out);
void wavanim_root_motion_destroy(wavanim_root_motion* root_motion);
/* The delta from `from` to `to` (unwrapped playback seconds), in the character's frame at `from`. */
wavanim_status wavanim_root_motion_delta(wavanim_root_motion* root_motion, float from, float to, int loop, wavanim_transform* out);

/* Events and sync markers, in time order. */
int wavanim_clip_event_count(const wavanim_clip* clip);
wavanim_status wavanim_clip_event(const wavanim_clip* clip, int index, wavanim_event* out);
/* The events crossed playing from `from` to `to` (see clip_events.h); writes up to `capacity` (at
 * most 64 per call) and returns how many were crossed (more than written: the array was short), or
 * -1 on a bad argument. */
int wavanim_events_crossed(const wavanim_clip* clip, float from, float to, int loop, wavanim_event* out, size_t capacity);

#ifdef __cplusplus
}
#endif

#endif /* WAVANIM_C_WAVANIM_H */
