/* The smallest firmware that runs a trajmicro model, in plain C: one generated model
 * (firmware_sgcn = our SGCN ETH weights at MaxAgents 8, see tests/target/CMakeLists.txt), a fixed
 * scene of three pedestrians, one forward pass, 20 sampled futures, a checksum of the output bits.
 * Everything is static: no heap, no libm, and the numbers are the same bits on every target. The
 * only C library calls are memcpy and printf (semihosting on the QEMU boards). */
#include <stdio.h>
#include <string.h>

#include "firmware_sgcn_c.h"

/* The model's state: ~45 KiB of arena and prediction, in .bss rather than on a small stack. */
static firmware_sgcn_scene scene;
static firmware_sgcn_prediction prediction;
static firmware_sgcn_workspace workspace;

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

  uint32_t checksum = 2166136261u;
  for (int t = 0; t < TRAJMICRO_PRED_LEN; ++t) {
    for (int i = 0; i < prediction.num_agents; ++i) {
      const trajmicro_step_gaussian* g = &prediction.head[t][i];
      checksum = fold(fold(fold(fold(fold(checksum, g->mean_dx), g->mean_dy), g->log_sx), g->log_sy), g->rho_raw);
    }
  }
  for (int k = 0; k < prediction.num_samples; ++k) {
    for (int i = 0; i < prediction.num_agents; ++i) {
      for (int t = 0; t < TRAJMICRO_PRED_LEN; ++t) {
        checksum = fold(fold(checksum, prediction.samples[k][i][t].x), prediction.samples[k][i][t].y);
      }
    }
  }
  /* Where agent 0 is predicted 4.8 s ahead (sample 0), in whole centimeters: no float printf. */
  const trajmicro_point end = prediction.samples[0][0][TRAJMICRO_PRED_LEN - 1];
  printf("agent 0, sample 0, +4.8 s: (%d, %d) cm\n", (int)(end.x * 100.0f), (int)(end.y * 100.0f));

  /* Bad input is a status, never a crash: an empty scene. */
  scene.num_agents = 0;
  printf("empty scene: %s\n", trajmicro_status_name(firmware_sgcn_predict(&scene, &prediction, &workspace)));

  printf("checksum 0x%08lx\n", (unsigned long)checksum);
  return 0;
}
