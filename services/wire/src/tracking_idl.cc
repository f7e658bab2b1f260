// IDL <-> message conversions for the moving-object queries.
#include "cairn/services/detail/idl_conversions.h"

namespace cairn::services::detail {
namespace {
proto::Vec3 V3(const Eigen::Vector3d& v) { return ToIdl(v); }
Eigen::Vector3d E3(const proto::Vec3& v) { return FromIdl(v); }
std::vector<proto::TrackSample4> Track(const std::vector<perception::TrackSample>& in) {
  std::vector<proto::TrackSample4> out;
  for (const auto& s : in) {
    proto::TrackSample4 x;
    x.t(s.t);
    x.position(V3(s.p_W));
    out.push_back(x);
  }
  return out;
}
std::vector<perception::TrackSample> Track(const std::vector<proto::TrackSample4>& in) {
  std::vector<perception::TrackSample> out;
  for (const auto& s : in) out.push_back({s.t(), E3(s.position())});
  return out;
}
}  // namespace

proto::ArcLengthRequest ToIdl(const ArcLengthRequestMsg& m) {
  proto::ArcLengthRequest r;
  r.id(m.id);
  r.s1(m.s1);
  r.s2(m.s2);
  return r;
}
ArcLengthRequestMsg FromIdl(const proto::ArcLengthRequest& r) { return {r.id(), r.s1(), r.s2()}; }
proto::ArcLengthReply ToIdl(const ArcLengthReplyMsg& m) {
  proto::ArcLengthReply r;
  r.id(m.id);
  r.status(ToIdl(m.status));
  r.message(m.message);
  r.s0(m.s0);
  r.sigma(m.sigma);
  return r;
}
ArcLengthReplyMsg FromIdl(const proto::ArcLengthReply& r) {
  return {r.id(), FromIdl(r.status()), r.message(), r.s0(), r.sigma()};
}

proto::PredictRequest ToIdl(const PredictRequestMsg& m) {
  proto::PredictRequest r;
  r.id(m.id);
  r.samples(Track(m.samples));
  r.horizon(m.horizon);
  r.attenuation(m.attenuation);
  r.transition(m.transition);
  return r;
}
PredictRequestMsg FromIdl(const proto::PredictRequest& r) {
  PredictRequestMsg m;
  m.id = r.id();
  m.samples = Track(r.samples());
  m.horizon = r.horizon();
  m.attenuation = r.attenuation() <= 0 ? 30 : r.attenuation();
  m.transition = r.transition() <= 0 ? 0.05 : r.transition();
  return m;
}
proto::PredictReply ToIdl(const PredictReplyMsg& m) {
  proto::PredictReply r;
  r.id(m.id);
  r.status(ToIdl(m.status));
  r.message(m.message);
  r.position(V3(m.prediction.position));
  r.velocity(V3(m.prediction.velocity));
  r.curvature(m.prediction.curvature);
  r.s0(m.prediction.s0);
  r.sigma(m.prediction.sigma);
  r.phi0(m.prediction.phi0);
  r.stride(m.prediction.stride);
  return r;
}
PredictReplyMsg FromIdl(const proto::PredictReply& r) {
  PredictReplyMsg m;
  m.id = r.id();
  m.status = FromIdl(r.status());
  m.message = r.message();
  m.prediction.position = E3(r.position());
  m.prediction.velocity = E3(r.velocity());
  m.prediction.curvature = r.curvature();
  m.prediction.s0 = r.s0();
  m.prediction.sigma = r.sigma();
  m.prediction.phi0 = r.phi0();
  m.prediction.stride = r.stride();
  return m;
}

proto::InterceptRequest ToIdl(const InterceptRequestMsg& m) {
  proto::InterceptRequest r;
  r.id(m.id);
  r.samples(Track(m.samples));
  r.robot(V3(m.robot));
  r.max_speed(m.max_speed);
  r.horizon(m.horizon);
  r.has_arm(m.arm.has_value());
  if (m.arm) {
    r.arm_chain(ToIdl(m.arm->chain));
    r.arm_q(std::vector<double>(m.arm->q.data(), m.arm->q.data() + m.arm->q.size()));
    auto pose = [](const Eigen::Vector3d& p, const Eigen::Vector3d& rpy) {
      proto::Pose6 x;
      x.position(V3(p));
      x.rpy(V3(rpy));
      return x;
    };
    r.base(pose(m.arm->base_position, m.arm->base_rpy));
    r.tool(pose(m.arm->tool_position, m.arm->tool_rpy));
    r.grasp(pose(m.arm->grasp_position, m.arm->grasp_rpy));
    r.max_joint_speed(m.arm->max_joint_speed);
  }
  return r;
}
InterceptRequestMsg FromIdl(const proto::InterceptRequest& r) {
  InterceptRequestMsg m;
  m.id = r.id();
  m.samples = Track(r.samples());
  m.robot = E3(r.robot());
  m.max_speed = r.max_speed();
  m.horizon = r.horizon() <= 0 ? 10 : r.horizon();
  if (r.has_arm()) {
    InterceptArmMsg a;
    a.chain = FromIdl(r.arm_chain());
    a.q = r.arm_q().empty() ? Eigen::VectorXd() : Eigen::Map<const Eigen::VectorXd>(r.arm_q().data(), r.arm_q().size());
    a.base_position = E3(r.base().position()), a.base_rpy = E3(r.base().rpy());
    a.tool_position = E3(r.tool().position()), a.tool_rpy = E3(r.tool().rpy());
    a.grasp_position = E3(r.grasp().position()), a.grasp_rpy = E3(r.grasp().rpy());
    a.max_joint_speed = r.max_joint_speed();
    m.arm = a;
  }
  return m;
}
proto::InterceptReply ToIdl(const InterceptReplyMsg& m) {
  proto::InterceptReply r;
  r.id(m.id);
  r.status(ToIdl(m.status));
  r.message(m.message);
  r.time(m.time);
  r.point(V3(m.point));
  r.robot_speed(m.robot_speed);
  r.arm(m.arm);
  r.joint_solution(std::vector<double>(m.joint_solution.data(), m.joint_solution.data() + m.joint_solution.size()));
  r.T6(ToIdl(Eigen::MatrixXd(m.T6)));
  r.gripper_yaw(m.gripper_yaw);
  r.sigma_min(m.sigma_min);
  r.joint_time(m.joint_time);
  return r;
}
InterceptReplyMsg FromIdl(const proto::InterceptReply& r) {
  InterceptReplyMsg m;
  m.id = r.id();
  m.status = FromIdl(r.status());
  m.message = r.message();
  m.time = r.time();
  m.point = E3(r.point());
  m.robot_speed = r.robot_speed();
  m.arm = r.arm();
  m.joint_solution = r.joint_solution().empty()
                         ? Eigen::VectorXd()
                         : Eigen::Map<const Eigen::VectorXd>(r.joint_solution().data(), r.joint_solution().size());
  const Eigen::MatrixXd T6 = FromIdl(r.T6());
  if (T6.rows() == 4 && T6.cols() == 4) m.T6 = T6;
  m.gripper_yaw = r.gripper_yaw();
  m.sigma_min = r.sigma_min();
  m.joint_time = r.joint_time();
  return m;
}

}  // namespace cairn::services::detail
