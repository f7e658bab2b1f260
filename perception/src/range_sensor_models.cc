#include "cairn/perception/range_sensor_models.h"

#include <cmath>

namespace cairn::perception {

Status ValidateCone(const ConeReading& r, const UltrasonicModel& m) {
  if (!r.origin_W.allFinite() || !r.axis_W.allFinite() || !(r.axis_W.norm() > 1e-9))
    return Error{"sonar origin and axis must be finite, axis non-zero"};
  if (!std::isfinite(r.range) || r.range < 0) return Error{"sonar range must be finite and >= 0"};
  if (!(m.max_range > 0) || !(m.half_angle > 0 && m.half_angle < M_PI / 2) || !(m.range_resolution > 0))
    return Error{"sonar model needs max_range > 0, half_angle in (0, pi/2), range_resolution > 0"};
  return Status();
}

void ConeUpdate(const ConeReading& r, const UltrasonicModel& m, double voxel, std::vector<Eigen::Vector3d>* free_W,
                std::vector<Eigen::Vector3d>* occupied_W) {
  const Eigen::Vector3d a = r.axis_W.normalized();
  const bool hit = r.range < m.max_range;
  // Half-thickness of the occupied arc: the range resolution, but never thinner than a voxel's
  // half-diagonal, so every voxel the echo sphere passes through is marked.
  const double half = std::max(m.range_resolution / 2, 0.87 * voxel);
  const double reach = hit ? r.range + half : m.max_range;
  const double clear = hit ? r.range - half : m.max_range;
  const double cos_half = std::cos(m.half_angle), radius = reach * std::sin(m.half_angle);
  // Scan the cone's bounding box on the voxel grid (cell centres).
  Eigen::Vector3d lo = r.origin_W.cwiseMin(r.origin_W + reach * a) - Eigen::Vector3d::Constant(radius);
  Eigen::Vector3d hi = r.origin_W.cwiseMax(r.origin_W + reach * a) + Eigen::Vector3d::Constant(radius);
  auto first = [&](double v) { return (std::floor(v / voxel) + 0.5) * voxel; };
  for (double x = first(lo.x()); x <= hi.x(); x += voxel)
    for (double y = first(lo.y()); y <= hi.y(); y += voxel)
      for (double z = first(lo.z()); z <= hi.z(); z += voxel) {
        const Eigen::Vector3d c(x, y, z), d = c - r.origin_W;
        const double dist = d.norm();
        if (dist > reach || dist < 1e-9) continue;
        if (d.dot(a) < cos_half * dist) continue;  // outside the cone
        if (dist < clear) free_W->push_back(c);
        else if (hit) occupied_W->push_back(c);
      }
}

Result<SensorSkin> SensorSkin::Create(std::vector<SkinCellSpec> cells, SkinCalibration cal) {
  SensorSkin s;
  if (cells.size() > 1023) {
    return Error{"a skin has at most 1023 sensorCells, got " + std::to_string(cells.size())};
  }
  if (cal.table.size() < 2) {
    return Error{"the calibration needs at least two (amplitude, range) pairs"};
  }
  for (size_t i = 1; i < cal.table.size(); ++i)
    if (!(cal.table[i].first < cal.table[i - 1].first) || !(cal.table[i].second > cal.table[i - 1].second)) {
      return Error{"calibration amplitudes must fall and ranges rise (pair " + std::to_string(i) + ")"};
    }
  for (size_t i = 0; i < cells.size(); ++i) {
    const auto& c = cells[i];
    if (c.address < 0 || c.address > 1022 || s.index_[c.address] >= 0) {
      return Error{"sensorCell address " + std::to_string(c.address) + " is out of 0..1022 or repeated"};
    }
    if (c.set < 0 || c.set > 255) {
      return Error{"sensorCell " + std::to_string(c.address) + ": set must be in 0..255"};
    }
    if (c.elements.empty() || c.elements.size() > 16) {
      return Error{"sensorCell " + std::to_string(c.address) + " has " + std::to_string(c.elements.size()) +
               " elements (1..16)"};
    }
    for (const auto& e : c.elements)
      if (!e.p_L.allFinite() || !e.n_L.allFinite() || !(e.n_L.norm() > 0) || e.link < 1) {
        return Error{"sensorCell " + std::to_string(c.address) + " has an element with a bad pose"};
      }
    s.index_[c.address] = static_cast<int>(i);
  }
  s.cells_ = std::move(cells);
  s.calibration_ = std::move(cal);
  return s;
}

void SensorSkin::EnableSet(int set, bool enabled) {
  if (set >= 0 && set < 256) set_enabled_[set] = enabled;
}
int SensorSkin::elements() const {
  int n = 0;
  for (const auto& c : cells_) n += static_cast<int>(c.elements.size());
  return n;
}

std::optional<double> SensorSkin::Range(double amplitude) const {
  const auto& t = calibration_.table;
  if (!(amplitude >= t.back().first)) return std::nullopt;
  if (amplitude >= t.front().first) return t.front().second;
  for (size_t i = 1; i < t.size(); ++i)
    if (amplitude >= t[i].first) {
      const double u = (amplitude - t[i].first) / (t[i - 1].first - t[i].first);
      return t[i].second + u * (t[i - 1].second - t[i].second);
    }
  return std::nullopt;
}

double SensorSkin::Amplitude(double range) const {
  const auto& t = calibration_.table;
  if (!(range <= std::min(t.back().second, calibration_.max_range))) return 0.0;  // also NaN
  if (range <= t.front().second) return t.front().first;
  for (size_t i = 1; i < t.size(); ++i)
    if (range <= t[i].second) {
      const double u = (range - t[i - 1].second) / (t[i].second - t[i - 1].second);
      return t[i - 1].first + u * (t[i].first - t[i - 1].first);
    }
  return 0.0;
}

Result<SensorSkin::ElementRay> SensorSkin::PlaceElement(const SkinCellSpec& cell, int k, int dof,
                                                               const Eigen::Isometry3d& X_WB,
                                                               const std::vector<Eigen::Isometry3d>& X_BF) const {
  const auto& e = cell.elements[static_cast<size_t>(k)];
  if (e.link > dof) {
    return Error{"sensorCell " + std::to_string(cell.address) + " is mounted on link " + std::to_string(e.link) +
             " of a " + std::to_string(dof) + "-link arm"};
  }
  const Eigen::Isometry3d X_WL = X_WB * X_BF[e.link];
  return ElementRay{cell.address, k, e.link, X_WL * e.p_L, X_WL.linear() * e.n_L.normalized()};
}

Result<std::vector<SensorSkin::ElementRay>> SensorSkin::ElementRays(const geometry::SerialChain& chain,
                                                                           const Eigen::VectorXd& q,
                                                                           const Eigen::Isometry3d& X_WB) const {
  CAIRN_RETURN_IF_ERROR(geometry::ValidateJointVector(chain, q));
  const auto X_BF = geometry::FramePoses(chain, q);
  std::vector<ElementRay> rays;
  for (const auto& cell : cells_) {
    if (!set_enabled_[cell.set]) continue;
    for (size_t k = 0; k < cell.elements.size(); ++k) {
      auto ray = PlaceElement(cell, static_cast<int>(k), chain.dof(), X_WB, X_BF);
      if (!ray) return ray.error();
      rays.push_back(*ray);
    }
  }
  return rays;
}

Result<std::vector<SensorSkin::Hit>> SensorSkin::Evaluate(const geometry::SerialChain& chain,
                                                                 const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WB,
                                                                 const std::vector<SkinReadingSample>& readings) const {
  CAIRN_RETURN_IF_ERROR(geometry::ValidateJointVector(chain, q));
  const auto X_BF = geometry::FramePoses(chain, q);
  std::vector<Hit> hits;
  for (const auto& r : readings) {
    if (r.address < 0 || r.address > 1022 || index_[r.address] < 0) {
      return Error{"unknown sensorCell address " + std::to_string(r.address)};
    }
    const auto& cell = cells_[index_[r.address]];
    if (r.element < 0 || r.element >= static_cast<int>(cell.elements.size())) {
      return Error{"sensorCell " + std::to_string(r.address) + " has no element " + std::to_string(r.element)};
    }
    if (!std::isfinite(r.amplitude)) {
      return Error{"sensorCell " + std::to_string(r.address) + " element " + std::to_string(r.element) +
               ": amplitude is not finite"};
    }
    if (!set_enabled_[cell.set]) continue;
    const auto ray = PlaceElement(cell, r.element, chain.dof(), X_WB, X_BF);
    if (!ray) return ray.error();
    const auto range = Range(r.amplitude);
    hits.push_back({r.address, r.element, ray->link, ray->p_W, ray->n_W, range.value_or(calibration_.max_range),
                    range.has_value()});
  }
  return hits;
}

void SkinUpdate(const std::vector<SensorSkin::Hit>& hits, double voxel, std::vector<Eigen::Vector3d>* free_W,
                std::vector<Eigen::Vector3d>* occupied_W) {
  for (const auto& h : hits) {
    // n_W is a direction: a non-unit one (from the wire) must not scale the ray.
    const Eigen::Vector3d n = h.n_W.normalized();
    const double clear = h.seen ? std::max(0.0, h.range - voxel / 2) : h.range;
    for (double s = voxel / 2; s < clear; s += voxel / 2) free_W->push_back(h.p_W + s * n);
    if (h.seen) occupied_W->push_back(h.p_W + h.range * n);
  }
}

}  // namespace cairn::perception
