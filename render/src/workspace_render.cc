#include "cairn/render/workspace_render.h"

#include <cairo.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "cairn/perception/octomap_quiet.h"
#include "cairn/render/plot.h"

namespace cairn::render {
namespace {

constexpr Rgba kReachable{0.1, 0.25, 0.7, 1}, kUnreachable{1, 1, 1, 1};

// One slice, aspect-true in metres: reachable cells dark blue on white. xy: the z layer `layer`;
// else the xz plane through the y row `layer`.
Status WriteSlice(const geometry::WorkspaceGrid& g, bool xy, int layer, const std::string& stem) {
  const int w = g.nx, h = xy ? g.ny : g.nz;
  const Eigen::Vector3d lo = g.min_corner, hi = g.min_corner + g.resolution * Eigen::Vector3d(g.nx, g.ny, g.nz);
  const double v0 = xy ? lo.y() : lo.z();
  // Shown: the reachable cells' bounding box with a margin (the whole box if none).
  int a0 = w, a1 = -1, b0 = h, b1 = -1;
  for (int a = 0; a < w; ++a)
    for (int b = 0; b < h; ++b)
      if (xy ? g.At(a, b, layer) : g.At(a, layer, b)) a0 = std::min(a0, a), a1 = std::max(a1, a), b0 = std::min(b0, b), b1 = std::max(b1, b);
  if (a1 < 0) a0 = 0, a1 = w - 1, b0 = 0, b1 = h - 1;
  const double m = 0.15 * std::max(a1 - a0 + 1, b1 - b0 + 1) * g.resolution;
  const PlotFrame f(std::max(lo.x(), lo.x() + a0 * g.resolution - m), std::min(hi.x(), lo.x() + (a1 + 1) * g.resolution + m),
                    std::max(v0, v0 + b0 * g.resolution - m),
                    std::min(xy ? hi.y() : hi.z(), v0 + (b1 + 1) * g.resolution + m), 640, 640);
  const Eigen::Vector3d c = g.Centre(0, xy ? 0 : layer, xy ? layer : 0);
  char title[160];
  std::snprintf(title, sizeof title, "Stewart workspace: %s slice at %s = %.3f m (%.0f mm cells)",
                xy ? "xy" : "xz", xy ? "z" : "y", xy ? c.z() : c.y(), g.resolution * 1000);
  int n = 0;
  return WritePicture(stem, f.canvas_width(), f.canvas_height(), false, [&](cairo_t* cr) {
    BeginPlot(cr, f, kUnreachable);
    cairo_set_source_rgb(cr, kReachable.r, kReachable.g, kReachable.b);
    n = 0;
    for (int a = 0; a < w; ++a)
      for (int b = 0; b < h; ++b) {
        if (!(xy ? g.At(a, b, layer) : g.At(a, layer, b))) continue;
        ++n;
        const double x = lo.x() + a * g.resolution, y = v0 + b * g.resolution;
        cairo_rectangle(cr, f.X(x), f.Y(y + g.resolution), g.resolution * f.pixels_per_unit_x() + 0.5,
                        g.resolution * f.pixels_per_unit_y() + 0.5);
      }
    cairo_fill(cr);
    EndPlot(cr, f, title, "x [m]", xy ? "y [m]" : "z [m]");
    const double y = DrawLegend(cr, f, {{LegendMark::kFill, kReachable, "reachable"},
                                        {LegendMark::kFill, kUnreachable, "not reachable"}},
                                f.top());
    DrawNote(cr, f, std::to_string(n) + " cells reachable", y);
  });
}

}  // namespace

Status WriteWorkspaceFiles(const geometry::WorkspaceGrid& g, const std::string& stem) {
  if (g.nx == 0) {
    return Error{"empty workspace grid"};
  }
  int best_layer = 0, best = -1;
  for (int k = 0; k < g.nz; ++k) {
    int n = 0;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) n += g.At(i, j, k);
    if (n > best) best = n, best_layer = k;
  }
  octomap::OcTree tree(g.resolution);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        if (g.At(i, j, k)) {
          const auto c = g.Centre(i, j, k);
          tree.updateNode(octomap::point3d(c.x(), c.y(), c.z()), true);
        }
  tree.updateInnerOccupancy();
  std::ofstream bt(stem + ".bt", std::ios::binary);  // the stream overload prints nothing
  CAIRN_RETURN_IF_ERROR(WriteSlice(g, true, best_layer, stem + "_xy"));
  CAIRN_RETURN_IF_ERROR(WriteSlice(g, false, g.ny / 2, stem + "_xz"));
  bool written = false;
  if (bt) {
    perception::detail_quiet::QuietOctoMap quiet;  // OctoMap's " done." would follow our output
    perception::detail_quiet::QuietStderrFd quiet_fd;
    written = static_cast<bool>(tree.writeBinary(bt));
  }
  if (!written) {
    return Error{"cannot write " + stem + ".bt"};
  }
  return Status();
}

}  // namespace cairn::render
