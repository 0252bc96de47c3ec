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
};

// Draws scene + truth + a prediction with its samples. Returns an empty string on success, else
// why not.
std::string plot_scene(const host::HostScene& scene, const host::HostTruth& truth,
                       const host::HostPrediction& prediction, const PlotRequest& request);

}  // namespace trajmicro::tool
