#include "cairn/perception/arc_length_filter.h"
#include "detail/track_chords.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace cairn::perception {

double RiceMeanFactor(double x) {
  // u(x) = sqrt(pi/2) e^{-x^2/4} ((1 + x^2/2) I0(x^2/4) + (x^2/2) I1(x^2/4)); for large x use the
  // exponentially scaled form to avoid overflow (e^{-y} I_n(y) ~ 1/sqrt(2 pi y)).
  const double y = 0.25 * x * x;
  double i0, i1;
  if (y < 500) {
    const double e = std::exp(-y);
    i0 = e * std::cyl_bessel_i(0.0, y);
    i1 = e * std::cyl_bessel_i(1.0, y);
  } else {
    const double base = 1.0 / std::sqrt(2 * M_PI * y);
    i0 = base * (1 + 1 / (8 * y));
    i1 = base * (1 - 3 / (8 * y));
  }
  return std::sqrt(M_PI / 2) * ((1 + 2 * y) * i0 + 2 * y * i1);
}

double RiceMomentRatio(double x) { return std::sqrt(x * x + 2) / RiceMeanFactor(x); }

double RiceDensity(double s, double s0, double sigma) {
  if (s < 0) return 0;
  const double z = s * s0 / (sigma * sigma);
  // Scaled Bessel keeps exp(-(s - s0)^2 / 2 sigma^2) * e^{-z} I0(z) finite for large z.
  const double scaled = z < 700 ? std::exp(-z) * std::cyl_bessel_i(0.0, z) : 1 / std::sqrt(2 * M_PI * z);
  return s / (sigma * sigma) * std::exp(-(s - s0) * (s - s0) / (2 * sigma * sigma)) * scaled;
}

std::optional<ArcLengthEstimate> EstimateArcLength(double s1, double s2) {
  if (!(std::isfinite(s1) && std::isfinite(s2) && s1 > 0 && s2 > 0)) return std::nullopt;
  const double p = s2 / s1;
  const double p_max = 2 / std::sqrt(M_PI);
  if (p >= p_max) return ArcLengthEstimate{0.0, s2 / std::sqrt(2.0)};  // x0 = 0
  if (p <= 1.0) return ArcLengthEstimate{s2, 0.0};                      // x0 = infinity
  // Offline table of u1 and its slope on x in [0, 60] (u1 decreasing). A query inverts the cubic
  // Hermite interpolant on its segment (no Bessel evaluations), then takes one secant step on the
  // true u1 with the interpolant's slope for full precision.
  struct Entry {
    double x, u, du;
  };
  static const std::vector<Entry> table = [] {
    std::vector<Entry> t;
    for (int i = 0; i <= 6000; ++i) {
      const double x = 0.01 * i, h = 1e-5;
      t.push_back({x, RiceMomentRatio(x),
                   (RiceMomentRatio(x + h) - RiceMomentRatio(std::max(0.0, x - h))) /
                       (x + h - std::max(0.0, x - h))});
    }
    return t;
  }();
  double x, slope;
  if (p < table.back().u) {
    // s0/sigma > 60: rare; plain Newton with numeric derivatives from the table's end.
    x = table.back().x;
    for (int k = 0; k < 60; ++k) {
      const double h = 1e-6 * std::max(1.0, x);
      slope = (RiceMomentRatio(x + h) - RiceMomentRatio(x - h)) / (2 * h);
      if (slope == 0) break;
      const double step = (RiceMomentRatio(x) - p) / slope;
      x = std::max(0.0, x - step);
      if (std::abs(step) < 1e-13 * std::max(1.0, x)) break;
    }
  } else {
    auto it = std::lower_bound(table.begin(), table.end(), p,
                               [](const Entry& e, double v) { return e.u > v; });
    if (it == table.begin()) ++it;
    const Entry& a = *(it - 1);
    const Entry& b = *it;
    const double h = b.x - a.x;
    // Hermite basis on t in [0, 1].
    auto hermite = [&](double t, double* dvalue) {
      const double t2 = t * t, t3 = t2 * t;
      const double value = (2 * t3 - 3 * t2 + 1) * a.u + (t3 - 2 * t2 + t) * h * a.du +
                           (-2 * t3 + 3 * t2) * b.u + (t3 - t2) * h * b.du;
      *dvalue = ((6 * t2 - 6 * t) * a.u + (3 * t2 - 4 * t + 1) * h * a.du +
                 (-6 * t2 + 6 * t) * b.u + (3 * t2 - 2 * t) * h * b.du) / h;
      return value;
    };
    double t = (p - a.u) / (b.u - a.u);
    for (int k = 0; k < 4; ++k) {
      double d;
      const double f = hermite(t, &d) - p;
      t = std::clamp(t - f / (d * h), 0.0, 1.0);
    }
    x = a.x + t * h;
    hermite(t, &slope);
    x = std::max(0.0, x - (RiceMomentRatio(x) - p) / slope);
  }
  // Eq. 17-18.
  return ArcLengthEstimate{s2 * x / std::sqrt(2 + x * x), s2 / std::sqrt(2 + x * x)};
}

KaiserWindow DesignKaiser(double A, double dw) {
  KaiserWindow w;
  // The formula gives 30.7 for the paper's A = 30, dw = 0.05; the paper uses M = 30, so round down.
  w.order = std::max(1, static_cast<int>(std::floor((A - 7.95) / (14.36 * dw))));
  if (A >= 50) w.beta = 0.1102 * (A - 8.7);
  else if (A > 21) w.beta = 0.5842 * std::pow(A - 21, 0.4) + 0.07886 * (A - 21);
  else w.beta = 0.0;
  const double norm = std::cyl_bessel_i(0.0, w.beta);
  double sum = 0;
  for (int n = 0; n <= w.order; ++n) {
    const double r = 1.0 - 2.0 * n / w.order;
    w.weights.push_back(std::cyl_bessel_i(0.0, w.beta * std::sqrt(std::max(0.0, 1 - r * r))) / norm);
    sum += w.weights.back();
  }
  for (double& v : w.weights) v /= sum;
  return w;
}

namespace detail {

size_t ChooseStride(const TrackSample* samples, size_t n) {
  // Chords over `stride` samples. At 60 Hz a slow object moves less per frame than the
  // triangulation noise, and per-frame bending is then mostly noise; the model of section 4.1
  // holds for any sampling interval, so we lengthen it (T -> stride T) until the moment ratio
  // p = s2/s1 says s0/sigma >= ~5 (p <= 1.02), or a third of the track.
  size_t stride = 1;
  for (;; ++stride) {  // moments only (no atan2) while choosing the stride
    double m1 = 0, m2 = 0;
    for (size_t k = stride; k < n; ++k) {
      const double d2 = (samples[k].p_W - samples[k - stride].p_W).head<2>().squaredNorm();
      m1 += std::sqrt(d2);
      m2 += d2;
    }
    const double count = static_cast<double>(n - stride);
    m1 /= count;
    m2 /= count;
    if (m1 > 0 && std::sqrt(m2) / m1 <= 1.02) break;
    if (3 * (stride + 1) > n) break;
  }
  return stride;
}

void AppendChord(const TrackSample* samples, size_t k, size_t stride, ChordSignals* c) {
  const Eigen::Vector3d d = samples[k].p_W - samples[k - stride].p_W;
  const double d2 = d.head<2>().squaredNorm();
  c->s.push_back(std::sqrt(d2));
  c->s_sq.push_back(d2);
  c->dz.push_back(d.z());
  c->heading.push_back(std::atan2(d.y(), d.x()));
  const size_t h = c->heading.size();
  if (h > stride) c->phi.push_back(std::remainder(c->heading[h - 1] - c->heading[h - 1 - stride], 2 * M_PI));
}

void BuildChords(const TrackSample* samples, size_t n, size_t stride, ChordSignals* c) {
  c->s.clear(), c->s_sq.clear(), c->dz.clear(), c->heading.clear(), c->phi.clear();
  for (size_t k = stride; k < n; ++k) AppendChord(samples, k, stride, c);
}

Result<Prediction> PredictFromChords(const TrackSample* samples, size_t n, size_t stride,
                                            const ChordSignals& c, double horizon, const KaiserWindow& window) {
  const double T_sample = (samples[n - 1].t - samples[0].t) / (n - 1);
  const double T = stride * T_sample;
  const std::vector<double>& wts = window.weights;
  // Kaiser moving average over the most recent taps (fewer if the track is short).
  auto smooth = [&](const std::vector<double>& v) {
    const size_t taps = std::min(v.size(), wts.size());
    double acc = 0, wsum = 0;
    for (size_t i = 0; i < taps; ++i) {
      const double w = wts[wts.size() - taps + i];
      acc += w * v[v.size() - taps + i];
      wsum += w;
    }
    return acc / wsum;
  };
  const double s1 = smooth(c.s), s2 = std::sqrt(smooth(c.s_sq));
  Prediction out;
  const auto est = EstimateArcLength(s1, s2);
  if (!est) {
    return Error{"the track does not move (zero arc length)"};
  }
  out.s0 = est->s0;
  out.sigma = est->sigma;
  out.phi0 = c.phi.empty() ? 0.0 : smooth(c.phi);
  const double vz = smooth(c.dz) / T;
  out.stride = static_cast<int>(stride);
  out.curvature = out.s0 > 0 ? std::tan(out.phi0) / out.s0 : 0.0;
  // Anchor: the window-weighted mean position and heading, which lag the newest sample by the
  // window's centre of mass; propagate the local frame (eq. 6) from there to the last sample.
  const size_t taps = std::min(n, wts.size());
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  double centre = 0, wsum = 0;
  for (size_t i = 0; i < taps; ++i) {
    const double w = wts[wts.size() - taps + i];
    anchor += w * samples[n - taps + i].p_W;
    centre += w * samples[n - taps + i].t;
    wsum += w;
  }
  anchor /= wsum;
  centre /= wsum;
  // Heading at the anchor: smoothed headings, unwrapped relative to the newest one.
  const std::vector<double>& heading = c.heading;
  double theta = 0, hw = 0;
  const size_t htaps = std::min(heading.size(), wts.size());
  for (size_t i = 0; i < htaps; ++i) {
    const double w = wts[wts.size() - htaps + i];
    theta += w * std::remainder(heading[heading.size() - htaps + i] - heading.back(), 2 * M_PI);
    hw += w;
  }
  theta = heading.back() + theta / hw;
  auto propagate = [&](Eigen::Vector3d p, double th, double duration) {
    // Continuous version of repeated Rot(z, phi0) Trans(x, s0): an arc of curvature kappa.
    const double v = out.s0 / T, len = v * duration, k = out.curvature;
    if (std::abs(k) < 1e-12) {
      p.head<2>() += len * Eigen::Vector2d(std::cos(th), std::sin(th));
    } else {
      p.x() += (std::sin(th + k * len) - std::sin(th)) / k;
      p.y() += (std::cos(th) - std::cos(th + k * len)) / k;
    }
    p.z() += vz * duration;
    return std::make_pair(p, th + k * len);
  };
  // A chord's heading belongs to its midpoint, half a chord before its end sample.
  const auto [last, theta_last] =
      propagate(anchor, theta + 0.5 * out.curvature * out.s0, samples[n - 1].t - centre);
  out.filtered_last = last;
  out.heading_last = theta_last;
  out.speed = out.s0 / T;
  out.vz = vz;
  out.t_last = samples[n - 1].t;
  const auto [ahead, theta_ahead] = propagate(last, theta_last, horizon);
  out.position = ahead;
  const double v = out.s0 / T;
  out.velocity = Eigen::Vector3d(v * std::cos(theta_ahead), v * std::sin(theta_ahead), vz);
  return out;
}

}  // namespace detail

Result<Prediction> PredictTrack(const std::vector<TrackSample>& samples, double horizon,
                                       const KaiserWindow& window) {
  const size_t n = samples.size();
  if (n < 3) {
    return Error{"need at least 3 samples, got " + std::to_string(n)};
  }
  for (size_t k = 0; k < n; ++k) {
    if (!std::isfinite(samples[k].t) || !samples[k].p_W.allFinite()) {
      return Error{"sample " + std::to_string(k) + " is not finite"};
    }
    if (k > 0 && !(samples[k].t > samples[k - 1].t)) {
      return Error{"sample times must increase strictly (sample " + std::to_string(k) + ")"};
    }
  }
  if (!std::isfinite(horizon) || horizon < 0) {
    return Error{"horizon must be finite and >= 0"};
  }
  const size_t stride = detail::ChooseStride(samples.data(), n);
  detail::ChordSignals chords;
  detail::BuildChords(samples.data(), n, stride, &chords);
  return detail::PredictFromChords(samples.data(), n, stride, chords, horizon, window);
}

Eigen::Vector3d Extrapolate(const Prediction& p, double tau) {
  const double len = p.speed * tau, k = p.curvature, th = p.heading_last;
  Eigen::Vector3d out = p.filtered_last;
  if (std::abs(k) < 1e-12) {
    out.head<2>() += len * Eigen::Vector2d(std::cos(th), std::sin(th));
  } else {
    out.x() += (std::sin(th + k * len) - std::sin(th)) / k;
    out.y() += (std::cos(th) - std::cos(th + k * len)) / k;
  }
  out.z() += p.vz * tau;
  return out;
}

Eigen::Vector3d AlphaBetaGamma::PredictAt(double t) const {
  const double dt = t - t_;
  return x_ + dt * v_ + 0.5 * dt * dt * acc_;
}

void AlphaBetaGamma::Update(double t, const Eigen::Vector3d& z) {
  if (n_ == 0) {
    x_ = z;
    t_ = t;
    ++n_;
    return;
  }
  const double dt = t - t_;
  if (!(dt > 0)) return;
  const Eigen::Vector3d xp = PredictAt(t), vp = v_ + dt * acc_;
  const Eigen::Vector3d r = z - xp;
  x_ = xp + a_ * r;
  v_ = vp + (b_ / dt) * r;
  acc_ = acc_ + (2 * g_ / (dt * dt)) * r;
  t_ = t;
  ++n_;
}

}  // namespace cairn::perception
