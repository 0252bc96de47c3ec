/* C interface of trajmicro: the value types and status codes that plain-C firmware shares with
 * the C++ core. Each generated model adds its own header <name>_c.h (fixed-capacity scene,
 * prediction and workspace structs, <name>_predict and <name>_sample). C99 + C11 _Alignas, or
 * C++; no heap, no I/O. The C++ core uses these very structs (trajmicro::Point and
 * trajmicro::StepGaussian are aliases of them), so outputs are written in place, never copied. */
#ifndef TRAJMICRO_C_API_H
#define TRAJMICRO_C_API_H

#include <stdint.h>

#ifdef __cplusplus
#define TRAJMICRO_ALIGN16 alignas(16)
extern "C" {
#else
#define TRAJMICRO_ALIGN16 _Alignas(16)
#endif

#define TRAJMICRO_OBS_LEN 8           /* observed steps (3.2 s at 2.5 Hz) */
#define TRAJMICRO_PRED_LEN 12         /* predicted steps (4.8 s) */
#define TRAJMICRO_NUM_AGENT_CLASSES 6 /* class ids 0..5: cart, skater, bus, car, pedestrian, biker */
#define TRAJMICRO_NO_CLASS (-1)       /* class id of an agent whose source has no class */
#define TRAJMICRO_ALL_OBSERVED 0xffu  /* observed_mask of an agent seen at every step */

typedef struct trajmicro_point {
  float x;
  float y;
} trajmicro_point;

/* One future step's displacement distribution: mean (mean_dx, mean_dy), sx = exp(log_sx),
 * sy = exp(log_sy), correlation tanh(rho_raw). */
typedef struct trajmicro_step_gaussian {
  float mean_dx;
  float mean_dy;
  float log_sx;
  float log_sy;
  float rho_raw;
} trajmicro_step_gaussian;

/* A goal-conditioned model's most goal hypotheses per agent (trajmicro::goals::kMaxCentres). */
#define TRAJMICRO_MAX_GOAL_HYPOTHESES 32
/* Bytes of the released sampler's draws and k-means state (sizeof trajmicro::ReleasedSamplerScratch:
 * 1000 points, then 4 x 1024 words). */
#define TRAJMICRO_RELEASED_SAMPLER_STATE_BYTES 24384

/* The released (trajectory-coherent) sampler's working memory, for a goal-conditioned model's
 * <name>_sample_released: its points, then its draws and k-means state. Contents on entry do not
 * matter. Apart from the workspace, so that firmware drawing only i.i.d. samples does not hold its
 * 24.1 KiB. */
typedef struct trajmicro_released_sampler_scratch {
  trajmicro_point points[TRAJMICRO_MAX_GOAL_HYPOTHESES];
  TRAJMICRO_ALIGN16 unsigned char state[TRAJMICRO_RELEASED_SAMPLER_STATE_BYTES];
} trajmicro_released_sampler_scratch;

/* ---- Streaming (trajmicro/track_buffer.hpp, docs/streaming.md) ---------------------------------- */

/* One tracked object at one tracker update, in the caller's coordinates. */
typedef struct trajmicro_detection {
  uint64_t track_id;
  double x;
  double y;
  int8_t class_id; /* 0..5, or TRAJMICRO_NO_CLASS */
} trajmicro_detection;

typedef struct trajmicro_world_point {
  double x;
  double y;
} trajmicro_world_point;

/* trajmicro_stream_default_config(): step 0.4 s, grace 1.2 s, fill 1.2 s, divisor 1. */
typedef struct trajmicro_stream_config {
  double step_seconds;       /* the model's observation step */
  double grace_seconds;      /* a track unseen for longer than this is evicted */
  double max_fill_seconds;   /* a gap up to this is filled linearly; a longer one restarts the track */
  double coordinate_divisor; /* model units = caller units / this */
} trajmicro_stream_config;

/* What one update did; detections refused one by one leave their track unseen at that instant. */
typedef struct trajmicro_update_report {
  int32_t applied;       /* detections taken */
  int32_t non_finite;    /* refused: a NaN or infinite coordinate */
  int32_t out_of_range;  /* refused: |x| or |y| above 1e9 */
  int32_t invalid_class; /* refused: class id outside 0..5 and not TRAJMICRO_NO_CLASS */
  int32_t refused_full;  /* new tracks refused: every slot holds a live track */
  int32_t started;       /* new tracks (an id reused after its eviction included) */
  int32_t restarted;     /* tracks whose history restarted after a gap above max_fill_seconds */
  int32_t evicted;       /* tracks dropped, unseen for more than grace_seconds */
} trajmicro_update_report;

/* A track buffer's state and its track slots: C code only holds them (in a model's <name>_tracks). */
typedef struct trajmicro_tracks_state {
  trajmicro_stream_config config;
  double grid_origin; /* the first update's timestamp */
  double last_update;
  int64_t current_step; /* the newest grid instant at or before last_update */
  uint8_t started;
} trajmicro_tracks_state;

typedef struct trajmicro_track_slot {
  uint64_t id;
  double last_time;
  double last_x;
  double last_y;
  int64_t first_step;
  int64_t end_step;
  double x[TRAJMICRO_OBS_LEN];
  double y[TRAJMICRO_OBS_LEN];
  uint8_t used;
  int8_t class_id;
} trajmicro_track_slot;

trajmicro_stream_config trajmicro_stream_default_config(void);

/* Same values as trajmicro::Status. */
typedef enum trajmicro_status {
  TRAJMICRO_OK = 0,
  TRAJMICRO_NO_AGENTS,               /* scene.num_agents == 0 */
  TRAJMICRO_TOO_MANY_AGENTS,         /* scene.num_agents above the model's capacity */
  TRAJMICRO_NON_FINITE_INPUT,        /* a NaN or +-Inf coordinate among the live agents */
  TRAJMICRO_COORDINATE_OUT_OF_RANGE, /* |x| or |y| above 1e6 */
  TRAJMICRO_TRACK_GAP,               /* a live agent misses one of the observed steps */
  TRAJMICRO_DUPLICATE_AGENT_ID,      /* two live agents carry the same id */
  TRAJMICRO_INVALID_CLASS_ID,        /* class id outside [0, 6) and not TRAJMICRO_NO_CLASS */
  TRAJMICRO_INVALID_ARGUMENT,        /* a null pointer, or a size outside its documented range */
  TRAJMICRO_MISALIGNED_BUFFER,       /* workspace not 16-byte aligned, scene or prediction not 4-byte */
  TRAJMICRO_OUTSIDE_MODEL_RANGE,     /* an observed step longer than the model's trained range */
  TRAJMICRO_STALE_UPDATE             /* a tracker update not after the previous one */
} trajmicro_status;

/* A short static name ("ok", "too_many_agents", ...); "unknown" for other values. */
const char* trajmicro_status_name(trajmicro_status status);

#ifdef __cplusplus
}
#endif

#endif /* TRAJMICRO_C_API_H */
