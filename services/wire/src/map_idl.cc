// IDL <-> message conversions for the world-model topics.
#include <Eigen/Geometry>
#include <cmath>

#include "cairn/perception/walsh_stereo.h"

#include "cairn/services/detail/idl_conversions.h"

namespace cairn::services::detail {

std::vector<uint8_t> ToIdl(const ByteString& b) { return std::vector<uint8_t>(b.bytes.begin(), b.bytes.end()); }
ByteString FromIdl(const std::vector<uint8_t>& octets) { return {std::string(octets.begin(), octets.end())}; }

SensorSample FromIdl(const proto::PointCloudSample& m) {
  SensorSample s;
  s.kind = SampleKind::kCloud;
  s.t = m.stamp();
  s.cloud.origin = FromIdl(m.origin());
  s.cloud.max_range = m.max_range();
  const auto& xyz = m.xyz();
  s.cloud.points.reserve(xyz.size() / 3);
  for (size_t i = 0; i + 2 < xyz.size(); i += 3) s.cloud.points.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  if (xyz.size() % 3 != 0) s.cloud.points.emplace_back(NAN, NAN, NAN);  // rejected by validation
  return s;
}

Result<SensorSample> FromIdl(const proto::StereoSample& m) {
  const size_t n = static_cast<size_t>(m.width()) * m.height();
  if (m.width() == 0 || m.height() == 0 || m.width() > 8192 || m.height() > 8192 || m.left().size() != n ||
      m.right().size() != n) {
    return Error{"stereo images must be width x height mono8 (" + std::to_string(m.width()) + " x " +
             std::to_string(m.height()) + ", got " + std::to_string(m.left().size()) + " and " +
             std::to_string(m.right().size()) + " bytes)"};
  }
  if (!(m.focal_px() > 0) || !(m.baseline() > 0) || !std::isfinite(m.cx()) || !std::isfinite(m.cy()) ||
      !FromIdl(m.camera_position()).allFinite() || !FromIdl(m.camera_rpy()).allFinite()) {
    return Error{"stereo camera needs focal_px > 0, baseline > 0 and a finite pose"};
  }
  perception::GrayImage L{int(m.width()), int(m.height()), std::vector<float>(m.left().begin(), m.left().end())};
  perception::GrayImage R{int(m.width()), int(m.height()), std::vector<float>(m.right().begin(), m.right().end())};
  perception::WalshStereoOptions o;
  o.max_disparity = m.max_disparity();
  if (m.window() > 0) o.window = m.window();
  if (m.sigma() >= 0) o.sigma = m.sigma();
  CAIRN_RETURN_IF_ERROR(perception::ValidateStereo(L, R, o));
  const auto d = perception::MatchWalshStereo(L, R, o);
  const auto pts = perception::DisparityToPoints(d.disparity, {m.focal_px(), m.baseline(), m.cx(), m.cy()});
  const Eigen::Vector3d rpy = FromIdl(m.camera_rpy());
  const Eigen::Matrix3d R_WC = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  const Eigen::Vector3d p_W = FromIdl(m.camera_position());
  SensorSample s;
  s.kind = SampleKind::kCloud;  // logged as the cloud it produced
  s.t = m.stamp();
  s.cloud.origin = p_W;
  s.cloud.max_range = m.max_range();
  for (const auto& p : pts) s.cloud.points.push_back((p_W + R_WC * Eigen::Vector3d(p[0], p[1], p[2])).cast<float>());
  return s;
}

proto::PointCloudSample ToIdl(const CloudSample& c, const std::string& sample_id, double stamp) {
  proto::PointCloudSample m;
  m.sample_id(sample_id);
  m.stamp(stamp);
  m.origin(ToIdl(c.origin));
  m.max_range(c.max_range);
  std::vector<float> xyz;
  xyz.reserve(3 * c.points.size());
  for (const auto& p : c.points) xyz.push_back(p.x()), xyz.push_back(p.y()), xyz.push_back(p.z());
  m.xyz(std::move(xyz));
  return m;
}

SensorSample FromIdl(const proto::RangeSample& m) {
  SensorSample s;
  s.kind = SampleKind::kSonar;
  s.t = m.stamp();
  s.sonar.reading = {FromIdl(m.origin()), FromIdl(m.axis()), m.range()};
  s.sonar.model.max_range = m.max_range();
  s.sonar.model.half_angle = m.field_of_view() / 2;
  s.sonar.model.range_resolution = m.range_resolution();
  return s;
}

proto::RangeSample ToIdl(const SonarSample& r, const std::string& sample_id, double stamp) {
  proto::RangeSample m;
  m.sample_id(sample_id);
  m.stamp(stamp);
  m.origin(ToIdl(r.reading.origin_W));
  m.axis(ToIdl(r.reading.axis_W));
  m.field_of_view(2 * r.model.half_angle);
  m.max_range(r.model.max_range);
  m.range(r.reading.range);
  m.range_resolution(r.model.range_resolution);
  return m;
}

SensorSample FromIdl(const proto::SkinSample& m) {
  SensorSample s;
  s.kind = SampleKind::kSkin;
  s.t = m.stamp();
  for (const auto& r : m.rays())
    s.skin.hits.push_back({r.address(), r.element(), r.link(), FromIdl(r.position()), FromIdl(r.direction()), r.range(),
                           r.seen()});
  return s;
}

proto::SkinSample ToIdl(const SkinRaySample& k, const std::string& sample_id, double stamp) {
  proto::SkinSample m;
  m.sample_id(sample_id);
  m.stamp(stamp);
  for (const auto& h : k.hits) {
    proto::SkinRay r;
    r.address(h.address);
    r.element(h.element);
    r.link(h.link);
    r.position(ToIdl(h.p_W));
    r.direction(ToIdl(h.n_W));
    r.range(h.range);
    r.seen(h.seen);
    m.rays().push_back(r);
  }
  return m;
}

}  // namespace cairn::services::detail
