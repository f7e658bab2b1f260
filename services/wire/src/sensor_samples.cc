#include "cairn/services/sensor_samples.h"

#include "cairn/bags/bag.h"

#include <algorithm>
#include <cmath>

namespace cairn::services {

namespace {

// OctoMap keys are 16 bits centred on the origin: coordinates beyond 32768 voxels wrap around.
bool InsideOctree(const Eigen::Vector3d& p, double resolution) {
  return p.allFinite() && p.cwiseAbs().maxCoeff() < 32767.0 * resolution;
}

std::string Where(const Eigen::Vector3d& p) {
  return "(" + geometry::FullPrecision(p.x()) + ", " + geometry::FullPrecision(p.y()) + ", " +
         geometry::FullPrecision(p.z()) + ")";
}

std::string OverBudget(double voxels, double resolution) {
  return "sample would touch about " + geometry::FullPrecision(std::ceil(voxels)) + " voxels at " +
         geometry::FullPrecision(resolution) + " m, more than the limit of " +
         geometry::FullPrecision(kMaxSampleVoxels);
}

}  // namespace

Status ValidateSample(const SensorSample& s, double resolution) {
  if (!std::isfinite(s.t)) return Error{"time stamp is not finite"};
  if (!(resolution > 0) || !std::isfinite(resolution)) return Error{"map resolution must be positive"};
  const double extent = 32767.0 * resolution;
  switch (s.kind) {
    case SampleKind::kCloud: {
      if (!s.cloud.origin.allFinite()) return Error{"cloud origin is not finite"};
      if (!InsideOctree(s.cloud.origin, resolution))
        return Error{"cloud origin " + Where(s.cloud.origin) + " is outside the map's extent of +-" +
               geometry::FullPrecision(extent) + " m"};
      if (std::isnan(s.cloud.max_range)) return Error{"cloud max_range is NaN"};
      if (s.cloud.max_range > 0 && s.cloud.max_range < 1e-3)
        return Error{"cloud max_range " + geometry::FullPrecision(s.cloud.max_range) + " m is below 1 mm (0 or negative: unlimited)"};
      if (s.cloud.points.size() > 10000000) return Error{"cloud has more than 10 million points"};
      if (s.cloud.ground > s.cloud.points.size())
        return Error{"cloud has " + std::to_string(s.cloud.ground) + " ground points but " +
                     std::to_string(s.cloud.points.size()) + " points"};
      if (s.cloud.model) CAIRN_RETURN_IF_ERROR(perception::ValidateSensorModel(*s.cloud.model));
      // Each ray is walked up to its end point or max_range, one voxel per step (Amanatides-Woo).
      double voxels = 0;
      for (size_t i = 0; i < s.cloud.points.size(); ++i) {
        const Eigen::Vector3d p = s.cloud.points[i].cast<double>();
        if (!p.allFinite()) return Error{"cloud point " + std::to_string(i) + " is not finite"};
        double length = (p - s.cloud.origin).norm();
        if (s.cloud.max_range > 0) length = std::min(length, s.cloud.max_range);
        else if (!InsideOctree(p, resolution))
          return Error{"cloud point " + std::to_string(i) + " " + Where(p) +
                 " is outside the map's extent of +-" + geometry::FullPrecision(extent) + " m"};
        voxels += 1.0 + 1.8 * length / resolution;  // at most |dx|+|dy|+|dz| <= sqrt(3) L steps
      }
      if (voxels > kMaxSampleVoxels) return Error{OverBudget(voxels, resolution)};
      return Status();
    }
    case SampleKind::kSonar: {
      CAIRN_RETURN_IF_ERROR(perception::ValidateCone(s.sonar.reading, s.sonar.model));
      const auto& m = s.sonar.model;
      const double reach = std::min(s.sonar.reading.range, m.max_range) + std::max(m.range_resolution, resolution);
      const Eigen::Vector3d a = s.sonar.reading.axis_W.normalized();
      if (!std::isfinite(reach) || !InsideOctree(s.sonar.reading.origin_W, resolution) ||
          !InsideOctree(s.sonar.reading.origin_W + reach * a, resolution))
        return Error{"sonar cone from " + Where(s.sonar.reading.origin_W) + " reaching " +
               geometry::FullPrecision(reach) + " m leaves the map's extent of +-" +
               geometry::FullPrecision(extent) + " m"};
      // The cone is scanned over its bounding box (perception::ConeUpdate).
      const double side = 2 * reach * std::sin(m.half_angle) + 2 * resolution;
      const double voxels = std::pow(side / resolution, 2) * (reach / resolution + 2);
      if (!(voxels <= kMaxSampleVoxels)) return Error{OverBudget(voxels, resolution)};
      return Status();
    }
    case SampleKind::kSkin:
      if (s.skin.hits.size() > 1023 * 16) return Error{"more skin rays than 1023 cells x 16 elements"};
      for (const auto& h : s.skin.hits) {
        // A direction: its norm must be well inside double's range, so normalising it is exact.
        if (!h.p_W.allFinite() || !h.n_W.allFinite() || !(h.n_W.norm() > 1e-9) || !(h.n_W.norm() < 1e9) ||
            !std::isfinite(h.range) || h.range < 0 ||
            h.range > 10)
          return Error{"skin ray of cell " + std::to_string(h.address) + " is not finite or out of range (" + geometry::FullPrecision(h.range) + ")"};
        if (!InsideOctree(h.p_W, resolution) || !InsideOctree(h.p_W + h.range * h.n_W.normalized(), resolution))
          return Error{"skin ray of cell " + std::to_string(h.address) + " at " + Where(h.p_W) +
                 " is outside the map's extent of +-" + geometry::FullPrecision(extent) + " m"};
      }
      return Status();
    case SampleKind::kCraters: {
      if (!(s.craters.depth > 0) || !std::isfinite(s.craters.depth)) return Error{"crater depth must be positive"};
      // The crater layer rasterises each crater's bounding box at the map resolution, testing every
      // cell against the ring and filling a column `depth` deep: bound that work like a cloud's.
      double voxels = 0;
      const double depth_cells = std::ceil(s.craters.depth / resolution);
      for (size_t i = 0; i < s.craters.craters.size(); ++i) {
        CAIRN_RETURN_IF_ERROR(geometry::ValidatePolygon(s.craters.craters[i], static_cast<int>(i)));
        Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
        for (const auto& v : s.craters.craters[i]) {
          if (!InsideOctree({v.x, v.y, 0}, resolution))
            return Error{"crater " + std::to_string(i) + " vertex (" + geometry::FullPrecision(v.x) + ", " +
                   geometry::FullPrecision(v.y) + ") is outside the map's extent"};
          lo = lo.cwiseMin(Eigen::Vector2d(v.x, v.y));
          hi = hi.cwiseMax(Eigen::Vector2d(v.x, v.y));
        }
        const Eigen::Vector2d cells = ((hi - lo) / resolution).array().ceil() + 1;
        voxels += cells.prod() * (depth_cells + static_cast<double>(s.craters.craters[i].size()));
        if (voxels > kMaxSampleVoxels) return Error{"crater layer: " + OverBudget(voxels, resolution)};
      }
      return Status();
    }
  }
  return Error{"unknown sample kind"};
}

double CombinedMaxRange(double sample, double option) {
  if (option <= 0) return sample;
  return sample > 0 ? std::min(sample, option) : option;
}

SensorSample SampleFromPlaced(const bags::PlacedScan& p, double max_range_option,
                              const std::optional<perception::SensorModel>& model) {
  SensorSample s;
  s.t = p.stamp;
  const double max_range = CombinedMaxRange(p.max_range, max_range_option);
  if (p.cone) {
    s.kind = SampleKind::kSonar;
    s.sonar.reading = {p.p_WS_W, p.cone->axis_W, std::min(p.cone->range, max_range)};
    s.sonar.model.max_range = max_range;
    s.sonar.model.half_angle = p.cone->half_angle;
    return s;
  }
  s.kind = SampleKind::kCloud;
  s.cloud.origin = p.p_WS_W;
  s.cloud.max_range = max_range;
  s.cloud.points.reserve(p.p_W.size());
  for (const auto& q : p.p_W) s.cloud.points.push_back(q.cast<float>());
  s.cloud.ground = static_cast<uint32_t>(p.ground);
  s.cloud.model = model;
  return s;
}

}  // namespace cairn::services
