// IDL <-> message conversions for the moving-object queries.
#include "cairn/services/detail/fields_idl.h"

namespace cairn::services::detail {

proto::InterceptRequest ToIdl(const InterceptRequestMsg& m) {
  proto::InterceptRequest r;
  r.id(m.id);
  PutIdl(m.samples, r.samples());
  r.robot(ToIdl(m.robot));
  r.max_speed(m.max_speed);
  r.horizon(m.horizon);
  r.has_arm(m.arm.has_value());
  if (m.arm) {
    r.arm_chain(ToIdl(m.arm->chain));
    r.arm_q(std::vector<double>(m.arm->q.data(), m.arm->q.data() + m.arm->q.size()));
    auto pose = [](const Eigen::Vector3d& p, const Eigen::Vector3d& rpy) {
      proto::Pose6 x;
      x.position(ToIdl(p));
      x.rpy(ToIdl(rpy));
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
  TakeIdl(r.samples(), m.samples);
  m.robot = FromIdl(r.robot());
  m.max_speed = r.max_speed();
  m.horizon = r.horizon() <= 0 ? 10 : r.horizon();
  if (r.has_arm()) {
    InterceptArmMsg a;
    a.chain = FromIdl(r.arm_chain());
    a.q = r.arm_q().empty() ? Eigen::VectorXd() : Eigen::Map<const Eigen::VectorXd>(r.arm_q().data(), r.arm_q().size());
    a.base_position = FromIdl(r.base().position()), a.base_rpy = FromIdl(r.base().rpy());
    a.tool_position = FromIdl(r.tool().position()), a.tool_rpy = FromIdl(r.tool().rpy());
    a.grasp_position = FromIdl(r.grasp().position()), a.grasp_rpy = FromIdl(r.grasp().rpy());
    a.max_joint_speed = r.max_joint_speed();
    m.arm = a;
  }
  return m;
}
}  // namespace cairn::services::detail
