#include "cairn/render/scene_render.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cairn/render/plot.h"

namespace cairn::render {
namespace {

using View = PlotFrame;

void RingPath(cairo_t* cr, const View& v, const geometry::Ring& ring) {
  if (ring.empty()) return;
  cairo_move_to(cr, v.X(ring[0].x), v.Y(ring[0].y));
  for (size_t i = 1; i < ring.size(); ++i) cairo_line_to(cr, v.X(ring[i].x), v.Y(ring[i].y));
  cairo_close_path(cr);
}

void Polyline(cairo_t* cr, const View& v, const std::vector<geometry::Vec2>& pts) {
  if (pts.empty()) return;
  cairo_move_to(cr, v.X(pts[0].x), v.Y(pts[0].y));
  for (size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr, v.X(pts[i].x), v.Y(pts[i].y));
}

void Label(cairo_t* cr, double x, double y, const std::string& text) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 12);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  cairo_move_to(cr, x + 7, y - 7);
  cairo_show_text(cr, text.c_str());
}

constexpr Rgba kGrownFill{1.0, 0.65, 0.2, 0.35}, kGrownLine{0.85, 0.45, 0.0, 1};
constexpr Rgba kCrater{0.35, 0.22, 0.1, 0.85}, kEdge{0.3, 0.3, 0.3, 0.35};
constexpr Rgba kObstacle{0.8, 0.1, 0.1, 1}, kTrace{0.0, 0.6, 0.2, 1};
constexpr Rgba kPlan{0.1, 0.3, 0.9, 1}, kReplan{0.1, 0.3, 0.9, 0.45}, kMark{0.1, 0.1, 0.1, 1};

// Distinct colours for labelled paths (Tableau 10, without the crater browns).
Rgba Palette(size_t k) {
  static const Rgba colours[] = {{0.12, 0.47, 0.71, 1}, {0.84, 0.15, 0.16, 1}, {0.17, 0.63, 0.17, 1},
                                 {0.58, 0.40, 0.74, 1}, {1.00, 0.50, 0.05, 1}, {0.89, 0.47, 0.76, 1},
                                 {0.09, 0.75, 0.81, 1}, {0.74, 0.74, 0.13, 1}, {0.50, 0.50, 0.50, 1}};
  return colours[k % (sizeof colours / sizeof colours[0])];
}

void Draw(cairo_t* cr, const Scene& s, const View& v) {
  BeginPlot(cr, v, {0.93, 0.93, 0.90, 1});
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
  for (const auto& region : s.grown) {  // grown obstacles: light orange with outline
    RingPath(cr, v, region.outer);
    for (const auto& hole : region.holes) RingPath(cr, v, hole);
    cairo_set_source_rgba(cr, kGrownFill.r, kGrownFill.g, kGrownFill.b, kGrownFill.a);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, kGrownLine.r, kGrownLine.g, kGrownLine.b);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
  for (const auto& ring : s.craters) {  // craters: dark brown
    RingPath(cr, v, ring);
    cairo_set_source_rgba(cr, kCrater.r, kCrater.g, kCrater.b, kCrater.a);
    cairo_fill(cr);
  }
  cairo_set_source_rgba(cr, kEdge.r, kEdge.g, kEdge.b, kEdge.a);
  cairo_set_line_width(cr, 0.5);
  for (const auto& [a, b] : s.visibility_edges) {
    cairo_move_to(cr, v.X(a.x), v.Y(a.y));
    cairo_line_to(cr, v.X(b.x), v.Y(b.y));
  }
  cairo_stroke(cr);
  for (const auto& o : s.obstacles) {
    cairo_arc(cr, v.X(o.center.x), v.Y(o.center.y), std::max(2.0, o.radius * v.pixels_per_unit_x()), 0, 2 * M_PI);
    cairo_set_source_rgb(cr, kObstacle.r, kObstacle.g, kObstacle.b);
    cairo_fill(cr);
  }
  for (size_t k = s.paths.size(); k-- > 0;) {  // the plan last, on top
    Polyline(cr, v, s.paths[k]);
    const Rgba c = k == 0 ? kPlan : kReplan;
    cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
    cairo_set_line_width(cr, k == 0 ? 2.5 : 1.2);
    cairo_stroke(cr);
  }
  for (size_t k = 0; k < s.labelled_paths.size(); ++k) {
    Polyline(cr, v, s.labelled_paths[k].second);
    const Rgba c = Palette(k);
    cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
    cairo_set_line_width(cr, 1.8);
    cairo_stroke(cr);
  }
  if (!s.trace.empty()) {
    Polyline(cr, v, s.trace);
    cairo_set_source_rgb(cr, kTrace.r, kTrace.g, kTrace.b);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, kMark.r, kMark.g, kMark.b);
  for (size_t k = 1; k < s.paths.size(); ++k) {  // where each replan started
    if (s.paths[k].empty()) continue;
    cairo_new_sub_path(cr);
    cairo_arc(cr, v.X(s.paths[k].front().x), v.Y(s.paths[k].front().y), 3.5, 0, 2 * M_PI);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  }
  const std::vector<geometry::Vec2>* ends =
      !s.paths.empty() ? &s.paths[0] : !s.labelled_paths.empty() ? &s.labelled_paths[0].second : nullptr;
  if (ends && !ends->empty()) {
    const auto start = ends->front(), goal = ends->back();
    cairo_arc(cr, v.X(start.x), v.Y(start.y), 5, 0, 2 * M_PI);
    cairo_fill(cr);
    cairo_rectangle(cr, v.X(goal.x) - 5, v.Y(goal.y) - 5, 10, 10);
    cairo_fill(cr);
    Label(cr, v.X(start.x), v.Y(start.y), "start");
    Label(cr, v.X(goal.x) - 40, v.Y(goal.y), "goal");
  }
  EndPlot(cr, v, s.title, "x [m]", "y [m]");
  std::vector<LegendEntry> legend;
  if (!s.craters.empty()) legend.push_back({LegendMark::kFill, kCrater, "crater"});
  if (!s.grown.empty()) {
    char buf[80];
    std::snprintf(buf, sizeof buf, "grown by %.2f m", s.grown_by);
    legend.push_back({LegendMark::kFill, kGrownFill, s.grown_by > 0 ? buf : "grown obstacle", kGrownLine});
  }
  if (!s.visibility_edges.empty()) legend.push_back({LegendMark::kLine, kEdge, "visibility graph", {}, 1});
  if (!s.paths.empty()) legend.push_back({LegendMark::kLine, kPlan, s.trace.empty() ? "shortest path" : "initial plan", {}, 2.5});
  if (s.paths.size() > 1) legend.push_back({LegendMark::kLine, kReplan, "replans", {}, 1.2});
  if (s.paths.size() > 1) legend.push_back({LegendMark::kRing, kMark, "replan point"});
  if (!s.trace.empty()) legend.push_back({LegendMark::kLine, kTrace, "driven trace", {}, 1.5});
  for (size_t k = 0; k < s.labelled_paths.size(); ++k)
    legend.push_back({LegendMark::kLine, Palette(k), s.labelled_paths[k].first, {}, 1.8});
  if (!s.obstacles.empty()) legend.push_back({LegendMark::kDot, kObstacle, "unexpected obstacle"});
  if (ends && !ends->empty()) {
    legend.push_back({LegendMark::kDot, kMark, "start"});
    legend.push_back({LegendMark::kSquare, kMark, "goal"});
  }
  double y = DrawLegend(cr, v, legend, v.top());
  for (const auto& note : s.notes) y = DrawNote(cr, v, note, y);
}

}  // namespace

Status RenderScene(const Scene& s, const std::string& stem) {
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  auto grow = [&](geometry::Vec2 p) {
    min_x = std::min(min_x, p.x);
    min_y = std::min(min_y, p.y);
    max_x = std::max(max_x, p.x);
    max_y = std::max(max_y, p.y);
  };
  for (const auto& r : s.grown)
    for (const auto& p : r.outer) grow(p);
  for (const auto& r : s.craters)
    for (const auto& p : r) grow(p);
  for (const auto& path : s.paths)
    for (const auto& p : path) grow(p);
  for (const auto& p : s.trace) grow(p);
  for (const auto& [label, path] : s.labelled_paths)
    for (const auto& p : path) grow(p);
  if (min_x > max_x) {
    min_x = min_y = 0;
    max_x = max_y = 1;
  }
  const double pad = 0.03 * std::max(max_x - min_x, max_y - min_y);
  const View view(min_x - pad, max_x + pad, min_y - pad, max_y + pad, 1100, 3000, true,
                  s.labelled_paths.empty() ? 200 : 250);
  return WritePicture(stem, view.canvas_width(), view.canvas_height(), true,
                      [&](cairo_t* cr) { Draw(cr, s, view); });
}

}  // namespace cairn::render
