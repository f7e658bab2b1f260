#include "cairn/sim/track_simulation.h"

#include <cairo.h>

#include "cairn/render/plot.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <deque>
#include <fstream>
#include <random>

#include "cairn/perception/arc_length_filter.h"
#include "cairn/perception/motion_energy.h"

namespace cairn::sim {
namespace {

using perception::GrayImage;

// Oval: two straights of length 1 m joined by semicircles of radius 0.4 m, at z = 0.05 m.
Eigen::Vector3d OvalAt(double s) {
  const double L = 1.0, R = 0.4, total = 2 * L + 2 * M_PI * R;
  s = std::fmod(s, total);
  if (s < 0) s += total;
  if (s < L) return {-L / 2 + s, -R, 0.05};
  s -= L;
  if (s < M_PI * R) {
    const double a = -M_PI / 2 + s / R;
    return {L / 2 + R * std::cos(a), R * std::sin(a), 0.05};
  }
  s -= M_PI * R;
  if (s < L) return {L / 2 - s, R, 0.05};
  s -= L;
  const double a = M_PI / 2 + s / R;
  return {-L / 2 + R * std::cos(a), R * std::sin(a), 0.05};
}

constexpr double kFocalPixels = 300.0;

struct Camera {
  perception::CameraMatrix P;
  Eigen::Vector3d eye;
};

GrayImage Render(const Camera& cam, const GrayImage& background, const Eigen::Vector3d& object,
                 const Eigen::Vector3d& shadow, bool with_shadow, double noise, std::mt19937& rng) {
  GrayImage img = background;
  std::normal_distribution<float> n(0.0f, static_cast<float>(noise));
  constexpr double focal = kFocalPixels;
  auto blob = [&](const Eigen::Vector3d& X, double radius, float value, bool striped) {
    const Eigen::Vector2d u = perception::Project(cam.P, X);
    const double depth = (X - cam.eye).norm();
    const double r_px = focal * radius / depth;
    for (int y = std::max(0, int(u.y() - r_px - 1)); y < std::min(img.height, int(u.y() + r_px + 2)); ++y)
      for (int x = std::max(0, int(u.x() - r_px - 1)); x < std::min(img.width, int(u.x() + r_px + 2)); ++x) {
        const double d = std::hypot(x - u.x(), y - u.y());
        if (d > r_px) continue;
        img.At(x, y) = striped ? value * (0.75f + 0.25f * std::cos(0.9 * (x + y))) : value;
      }
  };
  if (with_shadow) blob(shadow, 0.05, 0.12f, false);
  blob(object, 0.04, 1.0f, true);
  for (float& p : img.pixels) p += n(rng);
  return img;
}

// Cartesian Kalman filters, one per axis: constant velocity (N = 2, white acceleration of
// spectral density q) and constant acceleration (N = 3, white jerk).
template <int N>
class AxisKalman {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  AxisKalman(double q, double r) : q_(q), r_(r) {}

  static Mat F(double dt) {
    Mat f = Mat::Identity();
    f(0, 1) = dt;
    if constexpr (N == 3) f(0, 2) = 0.5 * dt * dt, f(1, 2) = dt;
    return f;
  }
  Mat Q(double dt) const {
    Mat m;
    if constexpr (N == 2) {
      m << dt * dt * dt / 3, dt * dt / 2, dt * dt / 2, dt;
    } else {
      const double d2 = dt * dt, d3 = d2 * dt, d4 = d3 * dt, d5 = d4 * dt;
      m << d5 / 20, d4 / 8, d3 / 6, d4 / 8, d3 / 3, d2 / 2, d3 / 6, d2 / 2, dt;
    }
    return q_ * m;
  }
  void Update(double t, double z) {
    if (!init_) {
      x_.setZero();
      x_[0] = z;
      P_ = Mat::Identity();
      P_(0, 0) = r_;
      t_ = t;
      init_ = true;
      return;
    }
    const double dt = t - t_;
    const Mat f = F(dt);
    x_ = f * x_;
    P_ = f * P_ * f.transpose() + Q(dt);
    const double S = P_(0, 0) + r_;
    const Vec K = P_.col(0) / S;
    x_ += K * (z - x_[0]);
    P_ = (Mat::Identity() - K * Vec::Unit(0).transpose()) * P_;
    t_ = t;
  }
  double PredictAt(double t) const { return (F(t - t_) * x_)[0]; }

 private:
  double q_, r_, t_ = 0;
  bool init_ = false;
  Vec x_;
  Mat P_;
};

template <int N>
struct Kalman3 {
  AxisKalman<N> x, y, z;
  Kalman3(double q, double r) : x(q, r), y(q, r), z(q, r) {}
  void Update(double t, const Eigen::Vector3d& m) { x.Update(t, m.x()), y.Update(t, m.y()), z.Update(t, m.z()); }
  Eigen::Vector3d PredictAt(double t) const { return {x.PredictAt(t), y.PredictAt(t), z.PredictAt(t)}; }
};

}  // namespace

TrackSimulationResult SimulateTrack(const TrackSimulationOptions& o) {
  TrackSimulationResult res;
  std::mt19937 rng(o.seed);
  // Fixed cameras on a wide baseline, as in the paper's set-up.
  std::array<Camera, 2> cams;
  const Eigen::Vector3d target(0, 0, 0.05);
  for (int c = 0; c < 2; ++c) {
    const Eigen::Vector3d eye(c == 0 ? -1.2 : 1.2, -1.6, 1.3);
    cams[c] = {perception::LookAtCamera(eye, target, kFocalPixels, 128, 128), eye};
  }
  // Static textured backgrounds.
  std::array<GrayImage, 2> background;
  std::uniform_real_distribution<float> u(0.25f, 0.6f);
  for (auto& b : background) {
    b.width = b.height = 256;
    b.pixels.resize(256 * 256);
    for (float& p : b.pixels) p = u(rng);
    b = perception::GaussianSmooth(b, 1.5);
  }
  const double dt = 1.0 / o.frame_rate;
  const int frames = static_cast<int>(o.seconds * o.frame_rate);
  std::array<std::deque<GrayImage>, 2> window;
  struct Pending {
    double available, t;
    Eigen::Vector3d p;
  };
  std::deque<Pending> in_flight;
  std::vector<perception::TrackSample> samples;  // measurements received so far
  // Measurement arrivals and scoring instants, replayed afterwards through Kalman filters over a
  // grid of process-noise levels: the Cartesian filters get their best tuning (and the true
  // measurement variance), so the comparison is not won by mistuning them.
  struct Arrival {
    double t_now;
    std::vector<perception::TrackSample> batch;
  };
  std::vector<Arrival> arrivals;
  const perception::KaiserWindow kaiser = perception::DesignKaiser(30, 0.05);
  double se_raw = 0, se_paper = 0, se_tri = 0;
  int scored = 0;
  for (int k = 0; k < frames; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d truth = OvalAt(o.speed * t);
    // The shadow trails the train, offset away from the light.
    const Eigen::Vector3d shadow = truth + Eigen::Vector3d(0.04, 0.05, -0.05);
    for (int c = 0; c < 2; ++c) {
      window[c].push_back(Render(cams[c], background[c], truth, shadow, o.shadow, o.pixel_noise, rng));
      if (window[c].size() > 3) window[c].pop_front();
    }
    ++res.frames;
    if (window[0].size() == 3) {
      // 10 pixels per 60 ms in the paper = ~2.8 px/frame at 60 Hz; our object moves ~1 px/frame,
      // so the threshold is scaled to the same fraction of its image speed.
      const auto m0 = perception::MotionEnergyCentroid(window[0][0], window[0][1], window[0][2], 0.3, 1.0);
      const auto m1 = perception::MotionEnergyCentroid(window[1][0], window[1][1], window[1][2], 0.3, 1.0);
      const double t_mid = t - dt;
      if (m0.found && m1.found) {
        if (auto tri = perception::Triangulate(cams[0].P, m0.centroid, cams[1].P, m1.centroid)) {
          in_flight.push_back({t_mid + o.delay, t_mid, tri->point});
          se_tri += (tri->point - OvalAt(o.speed * t_mid)).squaredNorm();
          ++res.measurements;
        } else {
          ++res.missed;
        }
      } else {
        ++res.missed;
      }
    }
    // Measurements that arrive now.
    bool fresh = false;
    Arrival arrival{t, {}};
    while (!in_flight.empty() && in_flight.front().available <= t + 1e-9) {
      const Pending m = in_flight.front();
      in_flight.pop_front();
      samples.push_back({m.t, m.p});
      arrival.batch.push_back({m.t, m.p});
      fresh = true;
    }
    if (fresh) arrivals.push_back(arrival);
    if (!fresh || samples.size() < 40) continue;
    // Each estimator reports where the train is *now* (predicting across the latency).
    const size_t use = std::min<size_t>(samples.size(), 90);
    std::vector<perception::TrackSample> recent(samples.end() - use, samples.end());
    auto pred = perception::PredictTrack(recent, t - recent.back().t, kaiser);
    if (!pred) continue;
    TrackSimulationRow row;
    row.t = t;
    row.truth = truth;
    row.raw = samples.back().p_W;
    row.paper = pred->position;
    row.s0 = pred->s0;
    // Raw mean chord length over the most recent (up to) 31 chords, the paper's s1.
    const size_t stride = static_cast<size_t>(pred->stride);
    const size_t first = std::max(stride, recent.size() > 31 ? recent.size() - 31 : size_t{0});
    double s1 = 0;
    for (size_t i = first; i < recent.size(); ++i)
      s1 += (recent[i].p_W - recent[i - stride].p_W).head<2>().norm();
    row.s1 = first < recent.size() ? s1 / (recent.size() - first) : 0.0;
    res.rows.push_back(row);
    se_raw += (row.raw - truth).squaredNorm();
    se_paper += (row.paper - truth).squaredNorm();
    ++scored;
  }
  if (res.measurements > 0) res.rms_triangulation = std::sqrt(se_tri / res.measurements);
  const double r_axis = std::max(1e-8, res.rms_triangulation * res.rms_triangulation / 3);
  auto replay = [&](auto make, std::vector<Eigen::Vector3d>* out) {
    auto filter = make();
    size_t row = 0;
    double se = 0;
    out->assign(res.rows.size(), Eigen::Vector3d::Zero());
    for (const Arrival& a : arrivals) {
      for (const auto& m : a.batch) filter.Update(m.t, m.p_W);
      if (row < res.rows.size() && std::abs(res.rows[row].t - a.t_now) < 1e-9) {
        (*out)[row] = filter.PredictAt(a.t_now);
        se += ((*out)[row] - res.rows[row].truth).squaredNorm();
        ++row;
      }
    }
    return std::sqrt(se / std::max<size_t>(1, res.rows.size()));
  };
  double best_cv = 1e300, best_ca = 1e300;
  std::vector<Eigen::Vector3d> cv_out, ca_out, tmp;
  for (double q : {1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1.0, 10.0}) {
    const double e = replay([&] { return Kalman3<2>(q, r_axis); }, &tmp);
    if (e < best_cv) best_cv = e, cv_out = tmp, res.cv_q = q;
    const double f = replay([&] { return Kalman3<3>(q, r_axis); }, &tmp);
    if (f < best_ca) best_ca = f, ca_out = tmp, res.ca_q = q;
  }
  for (size_t i = 0; i < res.rows.size(); ++i) res.rows[i].cv = cv_out[i], res.rows[i].ca = ca_out[i];
  if (scored > 0) {
    res.rms_raw = std::sqrt(se_raw / scored);
    res.rms_paper = std::sqrt(se_paper / scored);
    res.rms_cv = best_cv;
    res.rms_ca = best_ca;
  }
  return res;
}

namespace {
struct Series {
  std::vector<Eigen::Vector2d> points;
  render::Rgba colour;
  std::string label;
};

// A line (or point) chart with axes and a legend; aspect-true when both axes are lengths.
Status Plot(const std::string& stem, const std::vector<Series>& series, bool points, bool aspect_true,
          const std::string& title, const std::string& x_label, const std::string& y_label) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& ser : series)
    for (const auto& p : ser.points) {
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    }
  if (x0 >= x1) x1 = x0 + 1;
  if (y0 >= y1) y1 = y0 + 1;
  const double mx = 0.03 * (x1 - x0), my = 0.05 * (y1 - y0);
  const render::PlotFrame f(x0 - mx, x1 + mx, y0 - my, y1 + my, 760, 520, aspect_true, 230);
  return render::WritePicture(stem, f.canvas_width(), f.canvas_height(), false, [&](cairo_t* cr) {
    render::BeginPlot(cr, f);
    for (const auto& ser : series) {
      cairo_set_source_rgba(cr, ser.colour.r, ser.colour.g, ser.colour.b, ser.colour.a);
      if (points) {
        for (const auto& p : ser.points) cairo_rectangle(cr, f.X(p.x()) - 1, f.Y(p.y()) - 1, 2, 2);
        cairo_fill(cr);
      } else {
        for (size_t i = 0; i < ser.points.size(); ++i)
          i == 0 ? cairo_move_to(cr, f.X(ser.points[i].x()), f.Y(ser.points[i].y()))
                 : cairo_line_to(cr, f.X(ser.points[i].x()), f.Y(ser.points[i].y()));
        cairo_set_line_width(cr, 1.2);
        cairo_stroke(cr);
      }
    }
    render::EndPlot(cr, f, title, x_label, y_label);
    std::vector<render::LegendEntry> legend;
    for (const auto& ser : series)
      legend.push_back({points ? render::LegendMark::kSquare : render::LegendMark::kLine, ser.colour, ser.label});
    render::DrawLegend(cr, f, legend, f.top());
  });
}
}  // namespace

Status WriteTrackOutputs(const TrackSimulationResult& r, const std::string& dir) {
  std::ofstream csv(dir + "/track.csv");
  csv << "t,truth_x,truth_y,truth_z,raw_x,raw_y,raw_z,paper_x,paper_y,paper_z,cv_x,cv_y,cv_z,"
         "ca_x,ca_y,ca_z,s1,s0\n";
  csv.precision(9);
  std::vector<Eigen::Vector2d> s1, s0, raw, paper, truth;
  for (const auto& row : r.rows) {
    csv << row.t;
    for (const auto* v : {&row.truth, &row.raw, &row.paper, &row.cv, &row.ca})
      csv << ',' << v->x() << ',' << v->y() << ',' << v->z();
    csv << ',' << row.s1 << ',' << row.s0 << '\n';
    s1.push_back({row.t, row.s1});
    s0.push_back({row.t, row.s0});
    raw.push_back(row.raw.head<2>());
    paper.push_back(row.paper.head<2>());
    truth.push_back(row.truth.head<2>());
  }
  if (!csv) {
    return Error{"cannot write " + dir + "/track.csv"};
  }
  // Built one by one: GCC 12 -O3 warns (falsely) on nested braced lists of Series.
  std::vector<Series> steps, positions;
  steps.push_back({s1, {0, 0, 0, 1}, "s1: smoothed raw step"});
  steps.push_back({s0, {0.6, 0.6, 0.6, 1}, "s0: recovered step"});
  positions.push_back({raw, {0, 0, 0, 1}, "raw (delayed) measurement"});
  positions.push_back({truth, {0.2, 0.7, 0.2, 1}, "truth"});
  positions.push_back({paper, {0.55, 0.55, 0.55, 1}, "paper's estimator"});
  CAIRN_RETURN_IF_ERROR(Plot(dir + "/track_s", steps, false, false,
                             "arc-length steps along the track (Allen et al., Fig. 12)", "t [s]", "step [m]"));
  return Plot(dir + "/track_xy", positions, true, true, "positions in the ground plane (Allen et al., Fig. 13)",
              "x [m]", "y [m]");
}

}  // namespace cairn::sim
