// `trajmicro plot`: one scene window drawn with cairo (PNG or SVG by the file extension): observed
// tracks (solid, dots at the observed steps), true futures (dashed), K sampled futures (thin,
// translucent), the predicted mean trajectory with 1-sigma ellipses of each future step's position
// covariance (the sum of the step covariances up to that step: the model's steps are independent),
// one colour per agent, and a scale bar in the data's units (meters, or pixels for SDD).
#pragma once

#include <string>

#include "trajmicro/host/evaluate.hpp"

namespace trajmicro::tool {

struct PlotRequest {
  std::string out_path;     // .png or .svg
  std::string title;        // model, split, window
  std::string unit;         // "m" or "px"
  float unit_scale = 1.0f;  // model units -> drawn units (10 for SDD pixels)
  int samples = 20;
  std::uint64_t seed = 0;
  std::uint32_t window_index = 0;  // the sampler key's window (as in eval)
};

// Draws scene + truth + the predictor's output. Returns an empty string on success, else why not.
std::string plot_scene(const host::HostScene& scene, const host::HostTruth& truth, host::HostPredictor& predictor,
                       const PlotRequest& request);

}  // namespace trajmicro::tool
