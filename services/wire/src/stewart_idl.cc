// IDL <-> message conversions for the Stewart-platform queries.
#include <string>

#include "cairn/services/detail/idl_conversions.h"

namespace cairn::services::detail {
namespace {

proto::Vec3 V3(const Eigen::Vector3d& v) { return ToIdl(v); }
Eigen::Vector3d E3(const proto::Vec3& v) { return FromIdl(v); }

proto::Pose6 P6(const geometry::PlatformPose& p) {
  proto::Pose6 out;
  out.position(V3(p.p_BP));
  out.rpy(V3(p.rpy));
  return out;
}
geometry::PlatformPose FromP6(const proto::Pose6& p) { return {E3(p.position()), E3(p.rpy())}; }

proto::StewartPlatformSpec Spec(const StewartPlatformMsg& m) {
  proto::StewartPlatformSpec s;
  s.preset(m.preset);
  if (!m.preset.empty()) return s;
  for (int i = 0; i < 6; ++i) {
    s.base().push_back(V3(m.platform.p_BBi[i]));
    s.plate().push_back(V3(m.platform.p_PPi[i]));
  }
  s.leg_min(m.platform.leg_min);
  s.leg_max(m.platform.leg_max);
  s.base_joint_max(m.platform.base_joint_max);
  s.plate_joint_max(m.platform.plate_joint_max);
  s.leg_diameter(m.platform.leg_diameter);
  s.interference_clearance(m.platform.interference_clearance);
  return s;
}

// A spec that cannot be resolved yields a platform that fails ValidatePlatform, so the handler
// answers INVALID_REQUEST with a message rather than the service guessing.
StewartPlatformMsg FromSpec(const proto::StewartPlatformSpec& s) {
  StewartPlatformMsg m;
  m.preset = s.preset();
  if (!m.preset.empty()) {
    if (auto p = geometry::PlatformPreset(m.preset)) m.platform = *p;
    else m.platform.leg_min = m.platform.leg_max = -1;  // invalid: unknown preset
    return m;
  }
  auto& p = m.platform;
  p.name = "custom";
  if (s.base().size() != 6 || s.plate().size() != 6) {
    p.leg_min = p.leg_max = -1;
    return m;
  }
  for (int i = 0; i < 6; ++i) {
    p.p_BBi[i] = E3(s.base()[i]);
    p.p_PPi[i] = E3(s.plate()[i]);
    p.base_axis_B[i] = Eigen::Vector3d::UnitZ();
    p.plate_axis_P[i] = -Eigen::Vector3d::UnitZ();
  }
  p.leg_min = s.leg_min();
  p.leg_max = s.leg_max();
  p.base_joint_max = s.base_joint_max();
  p.plate_joint_max = s.plate_joint_max();
  p.leg_diameter = s.leg_diameter();
  p.interference_clearance = s.interference_clearance();
  return m;
}

}  // namespace

proto::StewartCheckRequest ToIdl(const StewartCheckRequestMsg& m) {
  proto::StewartCheckRequest r;
  r.id(m.id);
  r.platform(Spec(m.platform));
  r.has_trajectory(m.trajectory.has_value());
  if (m.pose) r.pose(P6(*m.pose));
  if (m.trajectory) {
    proto::StewartTrajectory t;
    t.from(P6(m.trajectory->from));
    t.to(P6(m.trajectory->to));
    t.duration(m.trajectory->duration);
    t.accel_time(m.trajectory->accel_time);
    t.period(m.trajectory->period);
    for (const auto& p : m.trajectory->poses) t.poses().push_back(P6(p));
    r.trajectory(t);
  }
  return r;
}

StewartCheckRequestMsg FromIdl(const proto::StewartCheckRequest& r) {
  StewartCheckRequestMsg m;
  m.id = r.id();
  m.platform = FromSpec(r.platform());
  if (r.has_trajectory()) {
    geometry::PlatformTrajectory t;
    t.from = FromP6(r.trajectory().from());
    t.to = FromP6(r.trajectory().to());
    t.duration = r.trajectory().duration();
    t.accel_time = r.trajectory().accel_time();
    t.period = r.trajectory().period();
    for (const auto& p : r.trajectory().poses()) t.poses.push_back(FromP6(p));
    m.trajectory = t;
  } else {
    m.pose = FromP6(r.pose());
  }
  return m;
}

proto::StewartCheckReply ToIdl(const StewartCheckReplyMsg& m) {
  proto::StewartCheckReply r;
  r.id(m.id);
  r.status(ToIdl(m.status));
  r.message(m.message);
  r.feasible(m.feasible);
  r.leg_lengths(m.leg_lengths);
  for (const auto& v : m.violations) {
    proto::StewartViolation x;
    x.constraint(v.constraint);
    for (int leg : v.legs) x.legs().push_back(leg);
    x.margin(v.margin);
    x.time(v.time);
    r.violations().push_back(x);
  }
  r.samples(m.samples);
  return r;
}

StewartCheckReplyMsg FromIdl(const proto::StewartCheckReply& r) {
  StewartCheckReplyMsg m;
  m.id = r.id();
  m.status = FromIdl(r.status());
  m.message = r.message();
  m.feasible = r.feasible();
  m.leg_lengths = r.leg_lengths();
  for (const auto& v : r.violations()) {
    geometry::ConstraintViolation x;
    x.constraint = v.constraint();
    for (int leg : v.legs()) x.legs.push_back(leg);
    x.margin = v.margin();
    x.time = v.time();
    m.violations.push_back(x);
  }
  m.samples = r.samples();
  return m;
}

proto::StewartFkRequest ToIdl(const StewartFkRequestMsg& m) {
  proto::StewartFkRequest r;
  r.id(m.id);
  r.platform(Spec(m.platform));
  std::vector<double> legs(m.leg_lengths.begin(),
                           m.leg_lengths.begin() + std::min<size_t>(6, m.leg_lengths.size()));
  r.leg_lengths(legs);
  r.has_initial_pose(m.initial_pose.has_value());
  if (m.initial_pose) r.initial_pose(P6(*m.initial_pose));
  r.all(m.all);
  return r;
}

StewartFkRequestMsg FromIdl(const proto::StewartFkRequest& r) {
  StewartFkRequestMsg m;
  m.id = r.id();
  m.platform = FromSpec(r.platform());
  m.leg_lengths = r.leg_lengths();
  if (r.has_initial_pose()) m.initial_pose = FromP6(r.initial_pose());
  m.all = r.all();
  return m;
}

proto::StewartFkReply ToIdl(const StewartFkReplyMsg& m) {
  proto::StewartFkReply r;
  r.id(m.id);
  r.status(ToIdl(m.status));
  r.message(m.message);
  for (const auto& s : m.poses) {
    proto::StewartFkSolution x;
    x.pose(P6(s.pose));
    x.residual(s.residual);
    r.poses().push_back(x);
  }
  return r;
}

StewartFkReplyMsg FromIdl(const proto::StewartFkReply& r) {
  StewartFkReplyMsg m;
  m.id = r.id();
  m.status = FromIdl(r.status());
  m.message = r.message();
  for (const auto& s : r.poses()) m.poses.push_back({FromP6(s.pose()), s.residual(), 0});
  return m;
}

proto::StewartCalibrateRequest ToIdl(const StewartCalibrateRequestMsg& m) {
  proto::StewartCalibrateRequest r;
  r.id(m.id);
  r.platform(Spec(m.platform));
  for (const auto& x : m.measurements) {
    proto::PoseMeasurement pm;
    pm.pose(P6(x.pose));
    pm.leg_lengths(std::vector<double>(x.readings.data(), x.readings.data() + 6));
    r.measurements().push_back(pm);
  }
  r.method(m.method);
  r.max_iterations(m.max_iterations);
  return r;
}

StewartCalibrateRequestMsg FromIdl(const proto::StewartCalibrateRequest& r) {
  StewartCalibrateRequestMsg m;
  m.id = r.id();
  m.platform = FromSpec(r.platform());
  for (const auto& x : r.measurements()) {
    geometry::PoseMeasurement pm;
    pm.pose = FromP6(x.pose());
    // A short reading list cannot be rejected by type here; mark it invalid for the handler.
    pm.readings.setConstant(-1);
    for (size_t i = 0; i < std::min<size_t>(6, x.leg_lengths().size()); ++i)
      pm.readings[i] = x.leg_lengths()[i];
    m.measurements.push_back(pm);
  }
  m.method = r.method().empty() ? "leg_residual" : r.method();
  m.max_iterations = r.max_iterations() <= 0 ? 20 : r.max_iterations();
  return m;
}

proto::StewartCalibrateReply ToIdl(const StewartCalibrateReplyMsg& m) {
  proto::StewartCalibrateReply r;
  r.id(m.id);
  r.status(ToIdl(m.status));
  r.message(m.message);
  for (int i = 0; i < 6; ++i) {
    r.base().push_back(V3(m.params.b[i]));
    r.plate().push_back(V3(m.params.p[i]));
    r.offsets().push_back(m.params.offset[i]);
  }
  r.iterations(m.iterations);
  r.converged(m.converged);
  r.rms_history(m.rms_history);
  r.forward_solves(m.forward_solves);
  return r;
}

StewartCalibrateReplyMsg FromIdl(const proto::StewartCalibrateReply& r) {
  StewartCalibrateReplyMsg m;
  m.id = r.id();
  m.status = FromIdl(r.status());
  m.message = r.message();
  for (size_t i = 0; i < 6 && i < r.base().size() && i < r.plate().size() && i < r.offsets().size(); ++i) {
    m.params.b[i] = E3(r.base()[i]);
    m.params.p[i] = E3(r.plate()[i]);
    m.params.offset[i] = r.offsets()[i];
  }
  m.iterations = r.iterations();
  m.converged = r.converged();
  m.rms_history = r.rms_history();
  m.forward_solves = r.forward_solves();
  return m;
}

proto::StewartWorkspaceRequest ToIdl(const StewartWorkspaceRequestMsg& m) {
  proto::StewartWorkspaceRequest r;
  r.id(m.id);
  r.platform(Spec(m.platform));
  r.rpy(V3(m.rpy));
  r.resolution(m.resolution);
  r.has_box(m.box.has_value());
  if (m.box) {
    r.box_min(V3(m.box->first));
    r.box_max(V3(m.box->second));
  }
  r.has_orientation_at(m.orientation_at.has_value());
  if (m.orientation_at) r.orientation_at(V3(*m.orientation_at));
  return r;
}

StewartWorkspaceRequestMsg FromIdl(const proto::StewartWorkspaceRequest& r) {
  StewartWorkspaceRequestMsg m;
  m.id = r.id();
  m.platform = FromSpec(r.platform());
  m.rpy = E3(r.rpy());
  m.resolution = r.resolution();
  if (r.has_box()) m.box = std::make_pair(E3(r.box_min()), E3(r.box_max()));
  if (r.has_orientation_at()) m.orientation_at = E3(r.orientation_at());
  return m;
}

proto::StewartWorkspaceReply ToIdl(const StewartWorkspaceReplyMsg& m) {
  proto::StewartWorkspaceReply r;
  r.id(m.id);
  r.status(ToIdl(m.status));
  r.message(m.message);
  r.volume(m.grid.volume);
  r.reachable_cells(m.grid.count);
  r.cells({m.grid.nx, m.grid.ny, m.grid.nz});
  r.resolution(m.grid.resolution);
  r.box_min(V3(m.grid.min_corner));
  r.box_max(V3(m.grid.max_corner));
  r.has_orientation_range(m.orientation_range.has_value());
  if (m.orientation_range) {
    r.feasible_at_zero(m.orientation_range->feasible_at_zero);
    r.orientation_min(V3(m.orientation_range->min_angle));
    r.orientation_max(V3(m.orientation_range->max_angle));
  }
  return r;
}

StewartWorkspaceReplyMsg FromIdl(const proto::StewartWorkspaceReply& r) {
  StewartWorkspaceReplyMsg m;
  m.id = r.id();
  m.status = FromIdl(r.status());
  m.message = r.message();
  m.grid.volume = r.volume();
  m.grid.count = r.reachable_cells();
  if (r.cells().size() == 3) {
    m.grid.nx = r.cells()[0];
    m.grid.ny = r.cells()[1];
    m.grid.nz = r.cells()[2];
  }
  m.grid.resolution = r.resolution();
  m.grid.min_corner = E3(r.box_min());
  m.grid.max_corner = E3(r.box_max());
  if (r.has_orientation_range()) {
    geometry::OrientationRange o;
    o.feasible_at_zero = r.feasible_at_zero();
    o.min_angle = E3(r.orientation_min());
    o.max_angle = E3(r.orientation_max());
    m.orientation_range = o;
  }
  return m;
}

}  // namespace cairn::services::detail
