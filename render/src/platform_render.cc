#include "cairn/render/platform_render.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "cairn/render/plot.h"

namespace cairn::render {
namespace {

struct Projection {
  double scale, cx, cy;
  // Oblique view from azimuth -60 deg, elevation 20 deg.
  std::pair<double, double> operator()(const Eigen::Vector3d& p) const {
    const double az = -60 * M_PI / 180, el = 20 * M_PI / 180;
    const double x = std::cos(az) * p.x() - std::sin(az) * p.y();
    const double depth = std::sin(az) * p.x() + std::cos(az) * p.y();
    const double y = std::cos(el) * p.z() - std::sin(el) * depth;
    return {cx + scale * x, cy - scale * y};
  }
};

void Draw(cairo_t* cr, const geometry::StewartPlatform& p, const geometry::PlatformPose& pose,
          const std::vector<geometry::ConstraintViolation>& violations, double w, double h) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const Eigen::Matrix3d R = geometry::RotationFromRpy(pose.rpy);
  std::array<Eigen::Vector3d, 6> top;
  double extent = 0.1;
  for (int i = 0; i < 6; ++i) {
    top[i] = R * p.p_PPi[i] + pose.p_BP;
    extent = std::max({extent, p.p_BBi[i].norm(), top[i].norm()});
  }
  const Projection proj{0.4 * std::min(w - 200, h) / extent, (w - 200) / 2, h * 0.8};
  std::set<int> bad;
  for (const auto& v : violations) bad.insert(v.legs.begin(), v.legs.end());
  auto polygon = [&](const std::array<Eigen::Vector3d, 6>& pts, double r, double g, double b) {
    // Joint centres sorted by angle around their centroid make the outline.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& q : pts) c += q / 6.0;
    std::array<int, 6> order = {0, 1, 2, 3, 4, 5};
    std::sort(order.begin(), order.end(), [&](int a, int bb) {
      return std::atan2(pts[a].y() - c.y(), pts[a].x() - c.x()) <
             std::atan2(pts[bb].y() - c.y(), pts[bb].x() - c.x());
    });
    for (int k = 0; k < 6; ++k) {
      auto [x, y] = proj(pts[order[k]]);
      k == 0 ? cairo_move_to(cr, x, y) : cairo_line_to(cr, x, y);
    }
    cairo_close_path(cr);
    cairo_set_source_rgba(cr, r, g, b, 0.25);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, r, g, b);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  };
  polygon(p.p_BBi, 0.4, 0.4, 0.4);
  for (int i = 0; i < 6; ++i) {
    auto [x0, y0] = proj(p.p_BBi[i]);
    auto [x1, y1] = proj(top[i]);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    if (bad.count(i)) cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
    else cairo_set_source_rgb(cr, 0.1, 0.3, 0.8);
    cairo_set_line_width(cr, bad.count(i) ? 4.0 : 3.0);
    cairo_stroke(cr);
  }
  polygon(top, 0.1, 0.5, 0.2);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13);
  double y = 18;
  const std::string title = p.name + (violations.empty() ? ": feasible" : ": violations");
  cairo_move_to(cr, 10, y);
  cairo_show_text(cr, title.c_str());
  cairo_set_font_size(cr, 12);
  for (const auto& v : violations) {
    std::string line = v.constraint + " legs";
    for (int leg : v.legs) line += " " + std::to_string(leg);
    line += " margin " + std::to_string(v.margin);
    y += 16;
    cairo_move_to(cr, 10, y);
    cairo_show_text(cr, line.c_str());
  }
  // Scale bar: true for lengths parallel to the picture plane (the view is oblique, so no axes).
  const auto ticks = NiceTicks(0, extent, 3);
  const double bar = ticks.size() > 1 ? ticks[1] : extent / 2;
  const double bx = 20, by = h - 24, bl = bar * proj.scale;
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, bx, by);
  cairo_line_to(cr, bx + bl, by);
  cairo_move_to(cr, bx, by - 5);
  cairo_line_to(cr, bx, by + 5);
  cairo_move_to(cr, bx + bl, by - 5);
  cairo_line_to(cr, bx + bl, by + 5);
  cairo_stroke(cr);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g m (parallel to the picture)", bar);
  cairo_move_to(cr, bx + bl + 8, by + 4);
  cairo_show_text(cr, buf);
  cairo_move_to(cr, 10, h - 6);
  cairo_show_text(cr, "oblique view from azimuth -60 deg, elevation 20 deg; z up");
  const PlotFrame legend_frame(0, 1, 0, 1, w - 290, h - 80, false, 200);  // only for the legend's place
  DrawLegend(cr, legend_frame,
             {{LegendMark::kFill, {0.4, 0.4, 0.4, 0.25}, "base (joints B_i)", {0.4, 0.4, 0.4, 1}},
              {LegendMark::kFill, {0.1, 0.5, 0.2, 0.25}, "platform (joints P_i)", {0.1, 0.5, 0.2, 1}},
              {LegendMark::kLine, {0.1, 0.3, 0.8, 1}, "leg", {}, 3},
              {LegendMark::kLine, {0.85, 0.1, 0.1, 1}, "leg in a violated constraint", {}, 4}},
             40);
}

}  // namespace

Status RenderPlatform(const geometry::StewartPlatform& platform, const geometry::PlatformPose& pose,
                    const std::vector<geometry::ConstraintViolation>& violations,
                    const std::string& stem) {
  const double w = 900, h = 600;
  cairo_surface_t* png = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(png);
  Draw(cr, platform, pose, violations, w, h);
  cairo_destroy(cr);
  bool ok = cairo_surface_write_to_png(png, (stem + ".png").c_str()) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(png);
  cairo_surface_t* svg = cairo_svg_surface_create((stem + ".svg").c_str(), w, h);
  cr = cairo_create(svg);
  Draw(cr, platform, pose, violations, w, h);
  cairo_destroy(cr);
  cairo_surface_finish(svg);
  ok = ok && cairo_surface_status(svg) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(svg);
  if (!ok) return Error{"cannot write " + stem + ".png/.svg"};
  return Status();
}

}  // namespace cairn::render
