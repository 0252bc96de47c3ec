/* The generated C interface from a C11 translation unit (compiled with -std=c11 -pedantic -Werror):
 * the headers are C, and predict, both samplers and the track buffer run from C with the documented
 * statuses. The
 * bits are the C++ entry points' (tests/host/generated_model_test.cpp and the UniEdge family's
 * generated_test.cpp prove that); here only the C side's reach. Exit code 0 on success. */
#include <stdio.h>
#include <string.h>

#include "sgcn_eth_16_c.h"
#include "trajmicro/c_api.h"
#ifdef TRAJMICRO_HAVE_MODEL_uniedge_official_16
#include "uniedge_official_16_c.h"
#endif

static int failures = 0;

static void expect_status(trajmicro_status got, trajmicro_status want, const char* what) {
  if (got != want) {
    fprintf(stderr, "%s: %s, expected %s\n", what, trajmicro_status_name(got), trajmicro_status_name(want));
    ++failures;
  }
}

/* Three agents walking straight lines, as a tracker would hand them over. */
#define FILL_SCENE(scene)                                                        \
  do {                                                                           \
    int i_, t_;                                                                  \
    memset(&(scene), 0, sizeof(scene));                                          \
    (scene).num_agents = 3;                                                      \
    for (i_ = 0; i_ < 3; ++i_) {                                                 \
      for (t_ = 0; t_ < TRAJMICRO_OBS_LEN; ++t_) {                               \
        (scene).positions[i_][t_].x = (float)i_ + 0.1f * (float)((i_ + 1) * t_); \
        (scene).positions[i_][t_].y = -(float)i_ + 0.05f * (float)t_;            \
      }                                                                          \
      (scene).observed_mask[i_] = TRAJMICRO_ALL_OBSERVED;                        \
      (scene).agent_ids[i_] = 100 + i_;                                          \
      (scene).class_ids[i_] = TRAJMICRO_NO_CLASS;                                \
    }                                                                            \
  } while (0)

static sgcn_eth_16_scene sgcn_scene;
static sgcn_eth_16_prediction sgcn_prediction;
static sgcn_eth_16_workspace sgcn_workspace;

static void sgcn_from_c(void) {
  FILL_SCENE(sgcn_scene);
  expect_status(sgcn_eth_16_predict(&sgcn_scene, &sgcn_prediction, &sgcn_workspace), TRAJMICRO_OK, "sgcn predict");
  expect_status(sgcn_eth_16_sample(&sgcn_scene, &sgcn_prediction, 20, 1u, 0u, &sgcn_workspace), TRAJMICRO_OK,
                "sgcn sample");
  if (sgcn_prediction.num_agents != 3 || sgcn_prediction.num_samples != 20) {
    fprintf(stderr, "sgcn: %d agents, %d samples\n", sgcn_prediction.num_agents, sgcn_prediction.num_samples);
    ++failures;
  }
  expect_status(sgcn_eth_16_predict(&sgcn_scene, NULL, &sgcn_workspace), TRAJMICRO_INVALID_ARGUMENT,
                "sgcn predict, no prediction");
  sgcn_scene.agent_ids[2] = sgcn_scene.agent_ids[0];
  expect_status(sgcn_eth_16_predict(&sgcn_scene, &sgcn_prediction, &sgcn_workspace), TRAJMICRO_DUPLICATE_AGENT_ID,
                "sgcn predict, duplicate id");
}

static sgcn_eth_16_tracks sgcn_tracks;
static sgcn_eth_16_tracked_scene sgcn_tracked;

/* Two pedestrians in a map frame at 10 Hz for 2.8 s, through the model's track buffer. */
static void sgcn_streamed_from_c(void) {
  int tick;
  trajmicro_update_report report;
  expect_status(sgcn_eth_16_tracks_init(&sgcn_tracks, NULL), TRAJMICRO_OK, "tracks init");
  for (tick = 0; tick <= 28; ++tick) {
    const trajmicro_detection seen[2] = {{11u, 600000.0 + 0.1 * tick, 4100000.0, TRAJMICRO_NO_CLASS},
                                         {12u, 600003.0, 4100000.0 - 0.05 * tick, TRAJMICRO_NO_CLASS}};
    expect_status(sgcn_eth_16_tracks_update(&sgcn_tracks, 1.7e9 + tick / 10.0, seen, 2, &report), TRAJMICRO_OK,
                  "tracks update");
  }
  expect_status(sgcn_eth_16_tracks_scene(&sgcn_tracks, &sgcn_tracked), TRAJMICRO_OK, "tracks scene");
  if (sgcn_tracked.scene.num_agents != 2 || sgcn_tracked.track_ids[0] != 11u || report.applied != 2) {
    fprintf(stderr, "tracks: %d agents, first id %lu, %d applied\n", sgcn_tracked.scene.num_agents,
            (unsigned long)sgcn_tracked.track_ids[0], (int)report.applied);
    ++failures;
  }
  expect_status(sgcn_eth_16_predict(&sgcn_tracked.scene, &sgcn_prediction, &sgcn_workspace), TRAJMICRO_OK,
                "predict from the tracks");
  expect_status(sgcn_eth_16_tracks_update(&sgcn_tracks, 1.7e9, NULL, 0, NULL), TRAJMICRO_STALE_UPDATE,
                "tracks update, stale");
}

#ifdef TRAJMICRO_HAVE_MODEL_uniedge_official_16
static uniedge_official_16_scene uniedge_scene;
static uniedge_official_16_prediction iid_prediction, released_prediction;
static uniedge_official_16_workspace uniedge_workspace;
static trajmicro_released_sampler_scratch sampler;

static void uniedge_from_c(void) {
  FILL_SCENE(uniedge_scene);
  expect_status(uniedge_official_16_predict(&uniedge_scene, &iid_prediction, &uniedge_workspace), TRAJMICRO_OK,
                "uniedge predict");
  expect_status(uniedge_official_16_sample(&uniedge_scene, &iid_prediction, 4, 1u, 0u, &uniedge_workspace),
                TRAJMICRO_OK, "uniedge sample");
  expect_status(uniedge_official_16_sample_released(&uniedge_scene, &released_prediction, 4, 1u, 0u, &uniedge_workspace,
                                                    &sampler),
                TRAJMICRO_OK, "uniedge sample_released");
  /* Same hypotheses and heads, other draws. */
  if (released_prediction.num_samples != 4 ||
      memcmp(iid_prediction.head, released_prediction.head, sizeof iid_prediction.head) != 0 ||
      memcmp(iid_prediction.samples, released_prediction.samples, sizeof iid_prediction.samples[0] * 4) == 0) {
    fprintf(stderr, "uniedge: the released sampler's futures are not the i.i.d. one's of the same heads\n");
    ++failures;
  }
  expect_status(
      uniedge_official_16_sample_released(&uniedge_scene, &released_prediction, 4, 1u, 0u, &uniedge_workspace, NULL),
      TRAJMICRO_INVALID_ARGUMENT, "uniedge sample_released, no scratch");
  expect_status(uniedge_official_16_sample(&uniedge_scene, &iid_prediction, UNIEDGE_OFFICIAL_16_MAX_SAMPLES + 1, 1u, 0u,
                                           &uniedge_workspace),
                TRAJMICRO_INVALID_ARGUMENT, "uniedge sample, too many samples");
}
#endif

int main(void) {
  sgcn_from_c();
  sgcn_streamed_from_c();
#ifdef TRAJMICRO_HAVE_MODEL_uniedge_official_16
  uniedge_from_c();
#endif
  if (strcmp(trajmicro_status_name(TRAJMICRO_OUTSIDE_MODEL_RANGE), "outside_model_range") != 0) ++failures;
  printf("c_api_test: %d failure(s)\n", failures);
  return failures == 0 ? 0 : 1;
}
