#pragma once
// Builds the orocos-KDL chain for a Cairn DH chain (the comparison peer in tests and benchmarks).
// KDL::Segment(Joint(RotZ|TransZ), Frame::DH(a, alpha, d, theta)) moves about z of the previous
// frame and then applies Rz(theta) Tz(d) Tx(a) Rx(alpha): the same standard DH convention.
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include "cairn/geometry/serial_chain.h"

namespace cairn::testing {

inline KDL::Chain ToKdl(const geometry::SerialChain& c) {
  KDL::Chain k;
  for (const auto& j : c.joints) {
    const KDL::Joint joint(j.type == geometry::JointType::kRevolute ? KDL::Joint::RotZ : KDL::Joint::TransZ);
    k.addSegment(KDL::Segment(joint, KDL::Frame::DH(j.a, j.alpha, j.d, j.theta)));
  }
  return k;
}

inline KDL::JntArray ToKdl(const Eigen::VectorXd& q) {
  KDL::JntArray a(static_cast<unsigned>(q.size()));
  a.data = q;
  return a;
}

}  // namespace cairn::testing
