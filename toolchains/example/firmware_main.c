/* The smallest firmware that runs a trajmicro model, in plain C: one generated model
 * (firmware_sgcn = our SGCN ETH weights at MaxAgents 8, see tests/target/CMakeLists.txt), a fixed
 * scene of three pedestrians, one forward pass, 20 sampled futures, a checksum of the output bits.
 * Then the same three pedestrians as a tracker reports them: 10 Hz updates in map coordinates
 * (UTM-sized), through the model's track buffer (docs/streaming.md), to the same bits.
 * Everything is static: no heap, no libm, and the numbers are the same bits on every target. The
 * only C library calls are memcpy and printf (semihosting on the QEMU boards). */
#include <stdio.h>
#include <string.h>

#include "firmware_sgcn_c.h"

/* The model's state: ~45 KiB of arena and prediction, in .bss rather than on a small stack. */
static firmware_sgcn_scene scene;
static firmware_sgcn_prediction prediction;
static firmware_sgcn_workspace workspace;
static firmware_sgcn_tracks tracks;
static firmware_sgcn_tracked_scene tracked;

/* FNV-1a over the bits of a float. */
static uint32_t fold(uint32_t hash, float value) {
  uint32_t bits;
  memcpy(&bits, &value, sizeof bits);
  for (int byte = 0; byte < 4; ++byte) {
    hash ^= (bits >> (8 * byte)) & 0xffu;
    hash *= 16777619u;
  }
  return hash;
}

/* The checksum of a prediction's head and samples. */
static uint32_t checksum_of(const firmware_sgcn_prediction* p) {
  uint32_t checksum = 2166136261u;
  for (int t = 0; t < TRAJMICRO_PRED_LEN; ++t) {
    for (int i = 0; i < p->num_agents; ++i) {
      const trajmicro_step_gaussian* g = &p->head[t][i];
      checksum = fold(fold(fold(fold(fold(checksum, g->mean_dx), g->mean_dy), g->log_sx), g->log_sy), g->rho_raw);
    }
  }
  for (int k = 0; k < p->num_samples; ++k) {
    for (int i = 0; i < p->num_agents; ++i) {
      for (int t = 0; t < TRAJMICRO_PRED_LEN; ++t) {
        checksum = fold(fold(checksum, p->samples[k][i][t].x), p->samples[k][i][t].y);
      }
    }
  }
  return checksum;
}

/* The scene's pedestrians as a tracker sees them: 2.8 s of updates at 10 Hz, positions in a map
 * frame around (500032 m, 5400000 m), and one more pedestrian that the tracker loses after a
 * second. Leaves the predicted futures in `prediction`. */
static trajmicro_status predict_from_tracker(void) {
  const double east = 500032.0, north = 5400000.0;
  trajmicro_status status = firmware_sgcn_tracks_init(&tracks, NULL);
  for (int tick = 0; tick <= 28 && status == TRAJMICRO_OK; ++tick) {
    const double walked = 0.125 * tick; /* 1.25 m/s for tick / 10 s */
    const trajmicro_detection detections[4] = {
        {1u, east - 4.0 + walked, north, TRAJMICRO_NO_CLASS},
        {2u, east + 4.0 - walked, north + 0.3, TRAJMICRO_NO_CLASS},
        {3u, east, north + 2.0, TRAJMICRO_NO_CLASS},
        {0xfeedbeef00000004u, east + 10.0, north - walked, TRAJMICRO_NO_CLASS},
    };
    status = firmware_sgcn_tracks_update(&tracks, tick / 10.0, detections, tick < 10 ? 4 : 3, NULL);
  }
  if (status == TRAJMICRO_OK) status = firmware_sgcn_tracks_scene(&tracks, &tracked);
  if (status == TRAJMICRO_OK) status = firmware_sgcn_predict(&tracked.scene, &prediction, &workspace);
  if (status == TRAJMICRO_OK) status = firmware_sgcn_sample(&tracked.scene, &prediction, 20, 2026u, 0u, &workspace);
  return status;
}

int main(void) {
  /* Two pedestrians walking towards each other along y = 0 and y = 0.3 m at 1.25 m/s (0.5 m per
   * 0.4 s step), a third standing 2 m away. Positions in meters, oldest step first. */
  scene.num_agents = 3;
  for (int t = 0; t < TRAJMICRO_OBS_LEN; ++t) {
    scene.positions[0][t] = (trajmicro_point){-4.0f + 0.5f * (float)t, 0.0f};
    scene.positions[1][t] = (trajmicro_point){4.0f - 0.5f * (float)t, 0.3f};
    scene.positions[2][t] = (trajmicro_point){0.0f, 2.0f};
  }
  for (int i = 0; i < scene.num_agents; ++i) {
    scene.observed_mask[i] = TRAJMICRO_ALL_OBSERVED;
    scene.agent_ids[i] = 1 + i;
    scene.class_ids[i] = TRAJMICRO_NO_CLASS; /* SGCN has no class input */
  }

  trajmicro_status status = firmware_sgcn_predict(&scene, &prediction, &workspace);
  if (status == TRAJMICRO_OK) status = firmware_sgcn_sample(&scene, &prediction, 20, 2026u, 0u, &workspace);
  if (status != TRAJMICRO_OK) {
    printf("prediction failed: %s\n", trajmicro_status_name(status));
    return 1;
  }

  const uint32_t checksum = checksum_of(&prediction);
  /* Where agent 0 is predicted 4.8 s ahead (sample 0), in whole centimeters: no float printf. */
  const trajmicro_point end = prediction.samples[0][0][TRAJMICRO_PRED_LEN - 1];
  printf("agent 0, sample 0, +4.8 s: (%d, %d) cm\n", (int)(end.x * 100.0f), (int)(end.y * 100.0f));

  /* Bad input is a status, never a crash: an empty scene. */
  scene.num_agents = 0;
  printf("empty scene: %s\n", trajmicro_status_name(firmware_sgcn_predict(&scene, &prediction, &workspace)));

  printf("checksum 0x%08lx\n", (unsigned long)checksum);

  /* The same pedestrians from the tracker: the buffer's scene, relative to its local origin, is
   * the fixed scene's bits, so the prediction is too; the lost pedestrian is not in it. */
  const trajmicro_status streamed = predict_from_tracker();
  if (streamed != TRAJMICRO_OK) {
    printf("streaming failed: %s\n", trajmicro_status_name(streamed));
    return 1;
  }
  const uint32_t streamed_checksum = checksum_of(&prediction);
  /* Agent 0's sample 0 at +4.8 s in the map frame, in whole cm east and north of (500000, 5400000). */
  const trajmicro_point last = prediction.samples[0][0][TRAJMICRO_PRED_LEN - 1];
  const double map_east = tracked.origin.x + tracked.divisor * (double)last.x - 500000.0;
  const double map_north = tracked.origin.y + tracked.divisor * (double)last.y - 5400000.0;
  printf("streamed: %d tracks at t = %d ms, track %lu first, +4.8 s at (%d, %d) cm, checksum 0x%08lx (%s)\n",
         tracked.scene.num_agents, (int)(tracked.time * 1000.0 + 0.5), (unsigned long)tracked.track_ids[0],
         (int)(map_east * 100.0), (int)(map_north * 100.0), (unsigned long)streamed_checksum,
         streamed_checksum == checksum ? "the fixed scene's" : "DIFFERS");
  return streamed_checksum == checksum ? 0 : 1;
}
