#include "cairn/render/scene_render.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>

namespace cairn::render {
namespace {

struct View {
  double min_x, min_y, scale, height_px;
  double X(double x) const { return (x - min_x) * scale + 20; }
  double Y(double y) const { return height_px - ((y - min_y) * scale + 20); }
};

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

void Draw(cairo_t* cr, const Scene& s, const View& v, double w, double h) {
  cairo_set_source_rgb(cr, 0.93, 0.93, 0.90);
  cairo_rectangle(cr, 0, 0, w, h);
  cairo_fill(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
  for (const auto& region : s.grown) {  // grown obstacles: light orange with outline
    RingPath(cr, v, region.outer);
    for (const auto& hole : region.holes) RingPath(cr, v, hole);
    cairo_set_source_rgba(cr, 1.0, 0.65, 0.2, 0.35);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.85, 0.45, 0.0);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
  for (const auto& ring : s.craters) {  // craters: dark brown
    RingPath(cr, v, ring);
    cairo_set_source_rgba(cr, 0.35, 0.22, 0.1, 0.85);
    cairo_fill(cr);
  }
  cairo_set_source_rgba(cr, 0.3, 0.3, 0.3, 0.25);
  cairo_set_line_width(cr, 0.5);
  for (const auto& [a, b] : s.visibility_edges) {
    cairo_move_to(cr, v.X(a.x), v.Y(a.y));
    cairo_line_to(cr, v.X(b.x), v.Y(b.y));
  }
  cairo_stroke(cr);
  for (const auto& o : s.obstacles) {
    cairo_arc(cr, v.X(o.center.x), v.Y(o.center.y), o.radius * v.scale, 0, 2 * M_PI);
    cairo_set_source_rgb(cr, 0.8, 0.1, 0.1);
    cairo_fill(cr);
  }
  for (size_t k = 0; k < s.paths.size(); ++k) {
    Polyline(cr, v, s.paths[k]);
    cairo_set_source_rgba(cr, 0.1, 0.3, 0.9, k == 0 ? 1.0 : 0.45);
    cairo_set_line_width(cr, k == 0 ? 2.5 : 1.2);
    cairo_stroke(cr);
  }
  if (!s.trace.empty()) {
    Polyline(cr, v, s.trace);
    cairo_set_source_rgb(cr, 0.0, 0.6, 0.2);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  }
  for (const auto& path : s.paths) {
    for (const auto& p : {path.front(), path.back()}) {
      cairo_arc(cr, v.X(p.x), v.Y(p.y), 4, 0, 2 * M_PI);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      cairo_fill(cr);
    }
  }
  if (!s.title.empty()) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 13);
    cairo_move_to(cr, 10, 16);
    cairo_show_text(cr, s.title.c_str());
  }
}

}  // namespace

bool RenderScene(const Scene& s, const std::string& stem, std::string* error) {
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
  if (min_x > max_x) {
    min_x = min_y = 0;
    max_x = max_y = 1;
  }
  const double width_px = 1200;
  const double scale = (width_px - 40) / std::max(max_x - min_x, 1e-6);
  const double height_px = std::min(4000.0, (max_y - min_y) * scale + 40);
  const View view{min_x, min_y, std::min(scale, (height_px - 40) / std::max(max_y - min_y, 1e-6)),
                  height_px};

  cairo_surface_t* svg = cairo_svg_surface_create((stem + ".svg").c_str(), width_px, height_px);
  cairo_t* cr = cairo_create(svg);
  Draw(cr, s, view, width_px, height_px);
  cairo_destroy(cr);
  cairo_surface_finish(svg);
  const bool svg_ok = cairo_surface_status(svg) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(svg);

  cairo_surface_t* png = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(width_px),
                                                    static_cast<int>(height_px));
  cr = cairo_create(png);
  Draw(cr, s, view, width_px, height_px);
  cairo_destroy(cr);
  const bool png_ok = cairo_surface_write_to_png(png, (stem + ".png").c_str()) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(png);
  if (!svg_ok || !png_ok) {
    *error = "cannot write " + stem + ".svg/.png";
    return false;
  }
  return true;
}

}  // namespace cairn::render
