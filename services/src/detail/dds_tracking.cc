// IDL <-> message conversions for the moving-object queries.
#include "detail/dds_common.h"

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
  return r;
}
InterceptRequestMsg FromIdl(const proto::InterceptRequest& r) {
  InterceptRequestMsg m;
  m.id = r.id();
  m.samples = Track(r.samples());
  m.robot = E3(r.robot());
  m.max_speed = r.max_speed();
  m.horizon = r.horizon() <= 0 ? 10 : r.horizon();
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
  return m;
}

}  // namespace cairn::services::detail
