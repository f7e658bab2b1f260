#include "cairn/render/workspace_render.h"

#include <cairo.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <fstream>

namespace cairn::render {
namespace {

// One slice as an image, `pixels` per cell: reachable cells dark blue on white.
bool WriteSlice(const geometry::WorkspaceGrid& g, bool xy, int layer, const std::string& path) {
  const int w = g.nx, h = xy ? g.ny : g.nz;
  const int px = std::max(1, std::min(8, 800 / std::max(w, h)));
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w * px, h * px);
  cairo_t* cr = cairo_create(s);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0.1, 0.25, 0.7);
  for (int a = 0; a < w; ++a)
    for (int b = 0; b < h; ++b) {
      const bool on = xy ? g.At(a, b, layer) : g.At(a, layer, b);
      if (on) cairo_rectangle(cr, a * px, (h - 1 - b) * px, px, px);
    }
  cairo_fill(cr);
  cairo_destroy(cr);
  const bool ok = cairo_surface_write_to_png(s, path.c_str()) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(s);
  return ok;
}

}  // namespace

bool WriteWorkspaceFiles(const geometry::WorkspaceGrid& g, const std::string& stem,
                         std::string* error) {
  if (g.nx == 0) {
    *error = "empty workspace grid";
    return false;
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
  if (!WriteSlice(g, true, best_layer, stem + "_xy.png") ||
      !WriteSlice(g, false, g.ny / 2, stem + "_xz.png") || !bt || !tree.writeBinary(bt)) {
    *error = "cannot write " + stem + "_xy.png / _xz.png / .bt";
    return false;
  }
  return true;
}

}  // namespace cairn::render
