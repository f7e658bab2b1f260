#include "cairn/render/dexterity_map_render.h"

#include <cairo.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <fstream>

namespace cairn::render {

namespace {
// Dark blue (poor) -> yellow (good) for the normalised "goodness" g in [0, 1].
void Color(double g, double* r, double* gr, double* b) {
  g = std::clamp(g, 0.0, 1.0);
  *r = g;
  *gr = 0.2 + 0.7 * g;
  *b = 0.6 * (1 - g) + 0.1;
}
}  // namespace

bool WriteJointMapFiles(const geometry::JointGridMap& m, const std::string& stem, double clip, std::string* error) {
  const int ni = m.spec.cells_i, nj = m.spec.cells_j;
  std::ofstream csv(stem + ".csv");
  if (!csv) {
    *error = "cannot write " + stem + ".csv";
    return false;
  }
  csv << "q_i,q_j," << geometry::ToString(m.spec.measure) << ",sigma_ratio\n";
  csv.precision(10);
  double vmax = 0;
  for (int b = 0; b < nj; ++b)
    for (int a = 0; a < ni; ++a) {
      const double qi = m.spec.lo_i + (a + 0.5) * (m.spec.hi_i - m.spec.lo_i) / ni;
      const double qj = m.spec.lo_j + (b + 0.5) * (m.spec.hi_j - m.spec.lo_j) / nj;
      csv << qi << "," << qj << "," << m.value(b, a) << "," << m.sigma_ratio(b, a) << "\n";
      if (std::isfinite(m.value(b, a))) vmax = std::max(vmax, m.value(b, a));
    }
  const int px = std::max(2, 600 / ni), W = ni * px + 80, H = nj * px + 60;
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, W, H);
  cairo_t* cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const bool condition = m.spec.measure == geometry::DexterityMeasure::kConditionNumber;
  for (int b = 0; b < nj; ++b)
    for (int a = 0; a < ni; ++a) {
      const double v = m.value(b, a);
      const double g = condition ? 1.0 - std::log(std::clamp(std::isfinite(v) ? v : clip, 1.0, clip)) / std::log(clip)
                                 : (vmax > 0 ? v / vmax : 0);
      double r, gr, bl;
      Color(g, &r, &gr, &bl);
      cairo_set_source_rgb(cr, r, gr, bl);
      cairo_rectangle(cr, 50 + a * px, 20 + (nj - 1 - b) * px, px, px);
      cairo_fill(cr);
    }
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (auto [a, b] : m.singular_cells) {
    cairo_rectangle(cr, 50 + a * px, 20 + (nj - 1 - b) * px, px, px);
    cairo_fill(cr);
  }
  cairo_set_font_size(cr, 13);
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s over q%d in [%.2f, %.2f] (x), q%d in [%.2f, %.2f] (y); black: singular",
                geometry::ToString(m.spec.measure), m.spec.joint_i, m.spec.lo_i, m.spec.hi_i, m.spec.joint_j,
                m.spec.lo_j, m.spec.hi_j);
  cairo_move_to(cr, 50, H - 20);
  cairo_show_text(cr, buf);
  const auto st = cairo_surface_write_to_png(surf, (stem + ".png").c_str());
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  if (st != CAIRO_STATUS_SUCCESS) {
    *error = "cannot write " + stem + ".png";
    return false;
  }
  return true;
}

bool WriteReachableSet(const std::vector<geometry::ReachableSample>& samples, double resolution,
                       const std::string& path, std::string* error) {
  octomap::OcTree tree(resolution);
  std::ofstream csv(path + ".csv");
  csv << "x,y,z,value\n";
  for (const auto& s : samples) {
    tree.updateNode(octomap::point3d(s.p_0.x(), s.p_0.y(), s.p_0.z()), true);
    csv << s.p_0.x() << "," << s.p_0.y() << "," << s.p_0.z() << "," << s.value << "\n";
  }
  tree.updateInnerOccupancy();
  if (!tree.writeBinary(path)) {
    *error = "cannot write " + path;
    return false;
  }
  if (samples.empty()) return true;
  const double z0 = samples[0].p_0.z();
  for (const auto& s : samples)
    if (std::abs(s.p_0.z() - z0) > 1e-9) return true;  // spatial arm: the tree is the answer
  // Planar arm: a 2-D grid of the reachable cells with the best measure in each.
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY, vmax = 0;
  for (const auto& s : samples) {
    x0 = std::min(x0, s.p_0.x()), x1 = std::max(x1, s.p_0.x());
    y0 = std::min(y0, s.p_0.y()), y1 = std::max(y1, s.p_0.y());
    if (std::isfinite(s.value)) vmax = std::max(vmax, s.value);
  }
  const int nx = static_cast<int>((x1 - x0) / resolution) + 1, ny = static_cast<int>((y1 - y0) / resolution) + 1;
  if (nx > 4000 || ny > 4000) return true;
  std::vector<double> best(static_cast<size_t>(nx) * ny, -1);
  std::vector<int> count(best.size(), 0);
  for (const auto& s : samples) {
    const int i = static_cast<int>((s.p_0.x() - x0) / resolution), j = static_cast<int>((s.p_0.y() - y0) / resolution);
    const size_t k = static_cast<size_t>(j) * nx + i;
    best[k] = std::max(best[k], std::isfinite(s.value) ? s.value : 0.0);
    ++count[k];
  }
  std::ofstream grid(path + ".grid.csv");
  grid << "x,y,samples,best\n";
  const int px = std::max(1, 600 / std::max(nx, ny));
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, nx * px, ny * px);
  cairo_t* cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const size_t k = static_cast<size_t>(j) * nx + i;
      if (!count[k]) continue;
      grid << x0 + (i + 0.5) * resolution << "," << y0 + (j + 0.5) * resolution << "," << count[k] << "," << best[k]
           << "\n";
      double r, g, b;
      Color(vmax > 0 ? best[k] / vmax : 0, &r, &g, &b);
      cairo_set_source_rgb(cr, r, g, b);
      cairo_rectangle(cr, i * px, (ny - 1 - j) * px, px, px);
      cairo_fill(cr);
    }
  const auto st = cairo_surface_write_to_png(surf, (path + ".grid.png").c_str());
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
  if (st != CAIRO_STATUS_SUCCESS) {
    *error = "cannot write " + path + ".grid.png";
    return false;
  }
  return true;
}

}  // namespace cairn::render
