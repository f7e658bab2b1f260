#include "cairn/sim/arm_simulation.h"

#include <cairo.h>

#include "cairn/render/plot.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "cairn/geometry/arm_presets.h"
#include "cairn/planning/arm_world.h"

namespace cairn::sim {

Eigen::Vector3d MovingSphere::At(double t) const {
  return center0 + velocity * t + amplitude * std::sin(omega * t);
}

namespace {

double Radius(const geometry::SerialChain& c, int link) {
  return c.capsules.empty() ? 0.04 : c.capsules[link - 1].radius;
}

// Link i runs from frame i-1's origin to frame i's origin; expressed in frame i.
std::pair<Eigen::Vector3d, Eigen::Vector3d> LinkEnds_L(const geometry::SerialChain& c, int link) {
  const Eigen::Isometry3d X = geometry::DhTransform(c.joints[link - 1], 0.0);
  // Frame i-1's origin seen from frame i does not depend on q for a revolute joint (it lies on
  // the joint axis); for a prismatic joint the skin is laid out at q = 0 (a simplification).
  return {X.inverse().translation(), Eigen::Vector3d::Zero()};
}

// Distance along the ray p + s n (s >= 0) to the sphere surface; inf when missed.
double RaySphere(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3d& c, double r) {
  const Eigen::Vector3d m = p - c;
  const double b = m.dot(n), cc = m.squaredNorm() - r * r;
  if (cc <= 0) return 0;  // inside
  const double disc = b * b - cc;
  if (disc < 0 || b > 0) return std::numeric_limits<double>::infinity();
  return -b - std::sqrt(disc);
}

}  // namespace

std::vector<SkinElement> MakeSkin(const geometry::SerialChain& c, int per_link, bool planar) {
  std::vector<SkinElement> skin;
  for (int link = 1; link <= c.dof(); ++link) {
    const auto [a_L, b_L] = LinkEnds_L(c, link);
    const Eigen::Vector3d axis = b_L - a_L;
    const double len = axis.norm();
    const double r = Radius(c, link);
    if (len < 1e-9) continue;
    const Eigen::Vector3d u = axis / len;
    // Two directions perpendicular to the link; in the planar case one of them is the plane normal.
    Eigen::Vector3d e1 = planar ? Eigen::Vector3d(Eigen::Vector3d::UnitZ().cross(u)) : u.unitOrthogonal();
    if (e1.norm() < 1e-9) e1 = u.unitOrthogonal();
    e1.normalize();
    const Eigen::Vector3d e2 = u.cross(e1);
    const int around = planar ? 2 : 4;
    const int along = std::max(1, per_link / around);
    for (int k = 0; k < along; ++k) {
      const double s = (k + 0.5) / along;
      for (int m = 0; m < around; ++m) {
        const double phi = 2 * M_PI * m / around;
        const Eigen::Vector3d n = std::cos(phi) * e1 + std::sin(phi) * e2;
        skin.push_back({link, a_L + s * axis + r * n, n});
      }
    }
    // End caps look along the link.
    skin.push_back({link, b_L + r * u, u});
  }
  return skin;
}

perception::SensorSkin MakeSensorSkin(const geometry::SerialChain& chain, int per_link, bool planar) {
  std::vector<perception::SkinCellSpec> cells;
  int last_link = 0, in_row = 0;
  for (const auto& e : MakeSkin(chain, per_link, planar)) {
    if (e.link != last_link) last_link = e.link, in_row = 0;
    if (cells.empty() || cells.back().elements.size() == 16 || cells.back().set != e.link) {
      cells.push_back({32 * e.link + in_row++, e.link, {}});
    }
    cells.back().elements.push_back({e.link, e.p_L, e.n_L});
  }
  auto skin = perception::SensorSkin::Create(std::move(cells), {});
  if (!skin) throw std::logic_error("MakeSensorSkin: " + skin.message());  // a bug here, not bad input
  return std::move(*skin);
}

std::vector<planning::SkinReading> ReadSkin(const geometry::SerialChain&, const std::vector<Eigen::Isometry3d>& X_0F,
                                            const std::vector<SkinElement>& skin,
                                            const std::vector<MovingSphere>& obstacles, double t, double max_range) {
  std::vector<planning::SkinReading> out;
  for (const auto& e : skin) {
    const Eigen::Vector3d p = X_0F[e.link] * e.p_L, n = X_0F[e.link].linear() * e.n_L;
    double best = std::numeric_limits<double>::infinity();
    // One ray along the element normal: the 1993 cells report a single calibrated range.
    for (const auto& o : obstacles) best = std::min(best, RaySphere(p, n, o.At(t), o.radius));
    if (best < max_range) out.push_back({e.link, e.p_L, e.n_L, best});
  }
  return out;
}

ArmSimResult SimulateArm(const ArmSimConfig& cfg) {
  ArmSimResult res;
  const auto& c = cfg.chain;
  const auto skin = MakeSkin(c, cfg.elements_per_link, cfg.planar);
  res.skin_elements = static_cast<int>(skin.size());
  Eigen::VectorXd q = cfg.q0;
  size_t target = 0;
  res.min_clearance = std::numeric_limits<double>::infinity();
  double err_sum = 0;
  const int steps = static_cast<int>(std::round(cfg.duration / cfg.dt));
  for (int k = 0; k <= steps; ++k) {
    const double t = k * cfg.dt;
    const auto X = geometry::FramePoses(c, q);
    planning::ArmWorld world;
    for (const auto& o : cfg.obstacles) world.AddSphere({o.At(t), o.radius});
    const double clearance = world.MinClearance(c, X);
    res.min_clearance = std::min(res.min_clearance, clearance);
    const Eigen::Vector3d tool = X.back().translation();
    const Eigen::Vector3d goal = cfg.targets[std::min(target, cfg.targets.size() - 1)];
    const double err = (goal - tool).norm();
    err_sum += err;
    if (err < cfg.reached && target < cfg.targets.size()) {
      ++res.targets_reached;
      ++target;
    }
    Eigen::Vector3d v = cfg.target_gain * (goal - tool);
    if (v.norm() > cfg.max_speed) v *= cfg.max_speed / v.norm();
    std::vector<planning::ObstaclePoint> points;
    if (cfg.skin_enabled)
      points = planning::ObstaclePointsFromSkin(c, X, ReadSkin(c, X, skin, cfg.obstacles, t, cfg.gains.sensing_range),
                                                cfg.gains.sensing_range);
    planning::NullSpaceStep step;
    if (cfg.planar) {
      // Planar task: only vx, vy; the obstacle points lie in the plane as well.
      step = planning::ComputeNullSpaceStep(c, q, Eigen::Vector3d(v.x(), v.y(), 0), planning::TaskKind::kPosition,
                                            points, cfg.gains);
    } else {
      step = planning::ComputeNullSpaceStep(c, q, v, planning::TaskKind::kPosition, points, cfg.gains);
    }
    Eigen::VectorXd qdot = step.qdot;
    const double peak = qdot.cwiseAbs().maxCoeff();
    if (peak > cfg.max_joint_rate) qdot *= cfg.max_joint_rate / peak;  // keeps the direction
    res.steps_mode[static_cast<int>(step.mode)]++;
    res.trace.push_back({t, q, tool, goal, static_cast<int>(step.mode), clearance});
    if (k < steps) q += qdot * cfg.dt;
  }
  res.final_task_error = res.trace.empty() ? 0 : (res.trace.back().target - res.trace.back().tool).norm();
  res.mean_task_error = err_sum / std::max<size_t>(1, res.trace.size());
  return res;
}

ArmSimConfig ArmScenario(const std::string& name) {
  ArmSimConfig c;
  c.name = name;
  if (name == "planar3r") {
    c.chain = geometry::Puma600Planar();
    c.planar = true;
    c.q0 = Eigen::Vector3d(0.3, 1.2, 0.9);
    c.targets = {{0.55, 0.45, 0}, {0.3, 0.65, 0}, {0.6, 0.25, 0}};
    // Two spheres swing into the links (each would hit the arm if it held still): one at the
    // second link from the right, one down onto the first link.
    c.obstacles = {{{0.65, 0.30, 0}, {0, 0, 0}, {-0.2, 0, 0}, 0.35, 0.04},
                   {{0.15, 0.30, 0}, {0, 0, 0}, {0, -0.18, 0}, 0.5, 0.04}};
    c.duration = 20;
    c.gains.avoid_speed = 0.3;
    c.gains.threshold = 0.1;
  } else {
    c.chain = geometry::RoboticsResearch1207();
    c.q0.resize(7);
    c.q0 << 0.2, 0.6, 0.0, 1.2, 0.0, 0.6, 0.0;
    c.targets = {{0.55, 0.15, 0.55}, {0.45, -0.25, 0.7}, {0.6, 0.0, 0.4}};
    // One sphere swings sideways into the upper arm, one down onto the forearm.
    c.obstacles = {{{0.12, 0.25, 0.55}, {0, 0, 0}, {0, -0.2, 0}, 0.4, 0.06},
                   {{0.46, 0.09, 0.90}, {0, 0, 0}, {0, 0, -0.22}, 0.5, 0.05}};
    c.duration = 20;
  }
  return c;
}

namespace {

// One frame, aspect-true in metres: the plane of a planar arm, or the x-z side view of a spatial one.
void DrawFrame(cairo_t* cr, const render::PlotFrame& f, const ArmSimConfig& cfg, const ArmSimSample& s,
               bool side_view) {
  auto P = [&](const Eigen::Vector3d& p) {
    return std::pair<double, double>(f.X(p.x()), f.Y(side_view ? p.z() : p.y()));
  };
  render::BeginPlot(cr, f);
  const auto X = geometry::FramePoses(cfg.chain, s.q);
  const render::Rgba obstacle{0.85, 0.2, 0.2, 0.7}, link{0.2, 0.5, 0.8, 0.8}, target{0.1, 0.6, 0.1, 1};
  for (const auto& o : cfg.obstacles) {
    const auto [x, y] = P(o.At(s.t));
    cairo_set_source_rgba(cr, obstacle.r, obstacle.g, obstacle.b, obstacle.a);
    cairo_arc(cr, x, y, o.radius * f.pixels_per_unit_x(), 0, 2 * M_PI);
    cairo_fill(cr);
  }
  for (int i = 1; i <= cfg.chain.dof(); ++i) {
    const auto [x0, y0] = P(X[i - 1].translation());
    const auto [x1, y1] = P(X[i].translation());
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_width(cr, 2 * Radius(cfg.chain, i) * f.pixels_per_unit_x());
    cairo_set_source_rgba(cr, 0.2, 0.35 + 0.08 * i, 0.8, 0.8);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    cairo_stroke(cr);
  }
  const auto [tx, ty] = P(s.target);
  cairo_set_source_rgb(cr, target.r, target.g, target.b);
  cairo_arc(cr, tx, ty, 4, 0, 2 * M_PI);
  cairo_fill(cr);
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s  t = %.2f s  mode %d  clearance %.3f m", cfg.name.c_str(), s.t, s.mode,
                s.clearance);
  render::EndPlot(cr, f, buf, "x [m]", side_view ? "z [m]" : "y [m]");
  const double y = render::DrawLegend(cr, f,
                                      {{render::LegendMark::kLine, link, "link (capsule width)", {}, 6},
                                       {render::LegendMark::kDot, obstacle, "obstacle (sphere)"},
                                       {render::LegendMark::kDot, target, "tool target"}},
                                      f.top());
  render::DrawNote(cr, f, side_view ? "side view: x-z plane" : "the arm's plane", y);
}

}  // namespace

Status WriteArmSimFiles(const ArmSimConfig& cfg, const ArmSimResult& res, const std::string& dir,
                      const std::string& stem, int frame_every) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  std::ofstream csv(dir + "/" + stem + ".csv");
  if (!csv) {
    return Error{"cannot write " + dir + "/" + stem + ".csv"};
  }
  csv << "t";
  for (int i = 0; i < cfg.chain.dof(); ++i) csv << ",q" << i + 1;
  csv << ",tool_x,tool_y,tool_z,target_x,target_y,target_z,mode,clearance\n";
  csv.precision(9);
  for (const auto& s : res.trace) {
    csv << s.t;
    for (int i = 0; i < s.q.size(); ++i) csv << "," << s.q[i];
    csv << "," << s.tool.x() << "," << s.tool.y() << "," << s.tool.z() << "," << s.target.x() << ","
        << s.target.y() << "," << s.target.z() << "," << s.mode << "," << s.clearance << "\n";
  }
  // The view the frames always had (420 px/m), now with axes: planar x in [-0.48, 1.05] m,
  // y in [-0.19, 0.95] m; side view x in [-0.62, 0.9] m, z in [-0.1, 1.05] m.
  const render::PlotFrame f = cfg.planar ? render::PlotFrame(-0.48, 1.05, -0.19, 0.95, 640, 480)
                                         : render::PlotFrame(-0.62, 0.90, -0.10, 1.05, 640, 480);
  for (size_t k = 0; k < res.trace.size(); k += std::max(1, frame_every)) {
    char name[64];
    std::snprintf(name, sizeof name, "_%04zu", k / std::max(1, frame_every));
    CAIRN_RETURN_IF_ERROR(render::WritePicture(dir + "/" + stem + name, f.canvas_width(), f.canvas_height(), false,
                                               [&](cairo_t* cr) { DrawFrame(cr, f, cfg, res.trace[k], !cfg.planar); }));
  }
  return Status();
}

}  // namespace cairn::sim
