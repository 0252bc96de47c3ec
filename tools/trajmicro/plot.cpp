#include "plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>
#include <fontconfig/fontconfig.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include "trajmicro/sampling.hpp"

namespace trajmicro::tool {
namespace {

struct Rgb {
  double r, g, b;
};

// Evenly spaced hues at fixed saturation and value: distinct colours for any agent count.
Rgb agent_colour(int i, int n) {
  const double h = std::fmod(static_cast<double>(i) / std::max(n, 1) * 6.0 + 0.3, 6.0);
  const double s = 0.75, v = 0.85, c = v * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = v - c;
  const int sector = static_cast<int>(h);
  const Rgb table[6] = {{c, x, 0}, {x, c, 0}, {0, c, x}, {0, x, c}, {x, 0, c}, {c, 0, x}};
  const Rgb base = table[sector % 6];
  return {base.r + m, base.g + m, base.b + m};
}

// A 1, 2 or 5 times a power of ten, about a fifth of `span`.
double nice_length(double span) {
  const double target = span / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (const double k : {5.0, 2.0, 1.0}) {
    if (k * p <= target) return k * p;
  }
  return p;
}

struct View {
  double min_x, min_y, scale, margin, height;
  double px(double x) const { return margin + (x - min_x) * scale; }
  double py(double y) const { return height - margin - (y - min_y) * scale; }  // y up
};

}  // namespace

std::string plot_scene(const host::HostScene& scene, const host::HostTruth& truth,
                       const host::HostPrediction& prediction, const PlotRequest& request) {
  const int n = scene.live_agents();
  const double u = request.unit_scale;

  // Predicted mean positions and position covariances (sums of the independent step covariances).
  struct Ellipse {
    double cx, cy, sxx, sxy, syy;
  };
  std::vector<std::vector<Ellipse>> mean_path(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    double x = scene.positions[i][kObsLen - 1].x, y = scene.positions[i][kObsLen - 1].y;
    double sxx = 0, sxy = 0, syy = 0;
    for (int t = 0; t < kPredLen; ++t) {
      const StepGaussian& g = prediction.head[t][i];
      const double sx = std::exp(g.log_sx), sy = std::exp(g.log_sy), rho = std::tanh(g.rho_raw);
      x += g.mean_dx;
      y += g.mean_dy;
      sxx += sx * sx;
      sxy += rho * sx * sy;
      syy += sy * sy;
      mean_path[static_cast<std::size_t>(i)].push_back({x * u, y * u, sxx * u * u, sxy * u * u, syy * u * u});
    }
  }

  // View: everything observed, true and predicted (samples excluded: a wide tail would shrink the
  // scene), plus a margin.
  double min_x = 1e300, max_x = -1e300, min_y = 1e300, max_y = -1e300;
  auto extend = [&](double x, double y) {
    min_x = std::min(min_x, x);
    max_x = std::max(max_x, x);
    min_y = std::min(min_y, y);
    max_y = std::max(max_y, y);
  };
  for (int i = 0; i < n; ++i) {
    for (int t = 0; t < kObsLen; ++t) extend(scene.positions[i][t].x * u, scene.positions[i][t].y * u);
    for (int t = 0; t < kPredLen; ++t) {
      extend(truth.future[i][t].x * u, truth.future[i][t].y * u);
      const Ellipse& e = mean_path[static_cast<std::size_t>(i)][static_cast<std::size_t>(t)];
      extend(e.cx, e.cy);
    }
  }
  const double span = std::max({max_x - min_x, max_y - min_y, 1e-6});
  const double size = 900, margin = 60;
  const View view{min_x - 0.05 * span, min_y - 0.05 * span, (size - 2 * margin) / (1.1 * span), margin, size};

  const std::filesystem::path out(request.out_path);
  const bool svg = out.extension() == ".svg";
  if (!svg && out.extension() != ".png") return "--out must end in .png or .svg";
  cairo_surface_t* surface =
      svg ? cairo_svg_surface_create(request.out_path.c_str(), size, size)
          : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(size), static_cast<int>(size));
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);

  for (int i = 0; i < n; ++i) {
    const Rgb c = agent_colour(i, n);
    const auto& path = mean_path[static_cast<std::size_t>(i)];
    // Sampled futures.
    cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.18);
    cairo_set_line_width(cr, 1.0);
    for (int k = 0; k < prediction.num_samples; ++k) {
      cairo_move_to(cr, view.px(scene.positions[i][kObsLen - 1].x * u), view.py(scene.positions[i][kObsLen - 1].y * u));
      for (int t = 0; t < kPredLen; ++t) {
        cairo_line_to(cr, view.px(prediction.samples[k][i][t].x * u), view.py(prediction.samples[k][i][t].y * u));
      }
      cairo_stroke(cr);
    }
    // 1-sigma ellipses of the position at each future step.
    cairo_set_line_width(cr, 1.2);
    for (const Ellipse& e : path) {
      const double tr = e.sxx + e.syy, det = e.sxx * e.syy - e.sxy * e.sxy;
      const double root = std::sqrt(std::max(tr * tr / 4 - det, 0.0));
      const double l1 = tr / 2 + root, l2 = std::max(tr / 2 - root, 0.0);
      const double angle = std::atan2(l1 - e.sxx, e.sxy == 0 ? 1e-300 : e.sxy);
      const double a = std::sqrt(l1) * view.scale, b = std::sqrt(l2) * view.scale;
      if (!(a > 0.3) || !std::isfinite(a) || !std::isfinite(b)) continue;
      cairo_save(cr);
      cairo_translate(cr, view.px(e.cx), view.py(e.cy));
      cairo_rotate(cr, -(e.sxy == 0 ? (e.sxx >= e.syy ? 0.0 : M_PI / 2) : angle));
      cairo_scale(cr, a, std::max(b, 0.3));
      cairo_arc(cr, 0, 0, 1, 0, 2 * M_PI);
      cairo_restore(cr);
      cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.55);
      cairo_stroke(cr);
    }
    // Predicted mean trajectory.
    cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.9);
    cairo_set_line_width(cr, 1.5);
    cairo_move_to(cr, view.px(scene.positions[i][kObsLen - 1].x * u), view.py(scene.positions[i][kObsLen - 1].y * u));
    for (const Ellipse& e : path) cairo_line_to(cr, view.px(e.cx), view.py(e.cy));
    cairo_stroke(cr);
    // True future, dashed.
    const double dash[] = {6.0, 4.0};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_source_rgb(cr, c.r * 0.7, c.g * 0.7, c.b * 0.7);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, view.px(scene.positions[i][kObsLen - 1].x * u), view.py(scene.positions[i][kObsLen - 1].y * u));
    for (int t = 0; t < kPredLen; ++t)
      cairo_line_to(cr, view.px(truth.future[i][t].x * u), view.py(truth.future[i][t].y * u));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    // Observed track, solid, with a dot per observed step.
    cairo_set_source_rgb(cr, c.r * 0.6, c.g * 0.6, c.b * 0.6);
    cairo_set_line_width(cr, 2.5);
    for (int t = 0; t < kObsLen; ++t) {
      const double x = view.px(scene.positions[i][t].x * u), y = view.py(scene.positions[i][t].y * u);
      t == 0 ? cairo_move_to(cr, x, y) : cairo_line_to(cr, x, y);
    }
    cairo_stroke(cr);
    for (int t = 0; t < kObsLen; ++t) {
      cairo_arc(cr, view.px(scene.positions[i][t].x * u), view.py(scene.positions[i][t].y * u), 2.5, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }

  // Scale bar, bottom left, and the caption.
  const double bar = nice_length(span);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 3);
  cairo_move_to(cr, margin, size - margin / 2);
  cairo_line_to(cr, margin + bar * view.scale, size - margin / 2);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 14);
  char label[64];
  std::snprintf(label, sizeof label, "%g %s", bar, request.unit.c_str());
  cairo_move_to(cr, margin, size - margin / 2 - 8);
  cairo_show_text(cr, label);
  cairo_move_to(cr, margin, margin / 2);
  cairo_show_text(cr, request.title.c_str());
  cairo_set_font_size(cr, 12);
  cairo_move_to(cr, margin, margin / 2 + 18);
  char legend[160];
  std::snprintf(
      legend, sizeof legend,
      "observed (solid, dots), truth (dashed), mean prediction with 1-sigma position ellipses, %d samples (thin)",
      prediction.num_samples);
  cairo_show_text(cr, legend);

  cairo_destroy(cr);
  std::string error;
  if (!svg && cairo_surface_write_to_png(surface, request.out_path.c_str()) != CAIRO_STATUS_SUCCESS) {
    error = "cannot write " + request.out_path;
  }
  cairo_surface_finish(surface);
  if (error.empty() && cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS)
    error = "cairo failed writing " + request.out_path;
  cairo_surface_destroy(surface);
  // Release cairo's and fontconfig's process-wide caches (one picture per run), so leak checkers
  // see a clean exit.
  cairo_debug_reset_static_data();
  FcFini();
  return error;
}

}  // namespace trajmicro::tool
