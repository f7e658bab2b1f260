#pragma once
// Internal to services/: IDL <-> message conversions (the wire forms of proto/cairn.idl), used by
// the DDS server and client. Not part of the client library's API.
#include "cairn/common/result.h"
#include "cairn/proto/cairnPubSubTypes.h"
#include "cairn/services/path_messages.h"
#include "cairn/services/stewart_messages.h"
#include "cairn/services/tracking_messages.h"
#include "cairn/services/arm_messages.h"
#include "cairn/services/ginv_messages.h"
#include "cairn/services/map_messages.h"
#include "cairn/services/sensor_samples.h"

namespace cairn::services::detail {

proto::Vec3 ToIdl(const Eigen::Vector3d& v);
Eigen::Vector3d FromIdl(const proto::Vec3& v);
proto::QueryStatus ToIdl(QueryStatus status);
QueryStatus FromIdl(proto::QueryStatus status);
/// A reply's id, status and message, both ways (every IDL reply starts with them).
template <typename IdlReply>
void ReplyHeaderToIdl(const ReplyHeader& m, IdlReply* r) {
  r->id(m.id);
  r->status(ToIdl(m.status));
  r->message(m.message);
}
template <typename IdlReply>
void ReplyHeaderFromIdl(const IdlReply& r, ReplyHeader* m) {
  m->id = r.id();
  m->status = FromIdl(r.status());
  m->message = r.message();
}

std::vector<proto::Polygon2> ToIdl(const std::vector<geometry::Ring>& craters);
std::vector<geometry::Ring> FromIdl(const std::vector<proto::Polygon2>& polygons);

/// A preset name or a layout; an unknown preset or a layout without 6 legs comes back as a
/// platform that fails ValidatePlatform, so the handler answers INVALID_REQUEST with a message.
proto::StewartPlatformSpec ToIdl(const StewartPlatformMsg& msg);
StewartPlatformMsg FromIdl(const proto::StewartPlatformSpec& idl);

proto::ArmChain ToIdl(const ArmChainMsg& msg);
proto::BoxIdl ToIdl(const planning::BoxObstacle& box);
planning::BoxObstacle FromIdl(const proto::BoxIdl& box);
proto::Polygon2 ToIdl(const std::vector<Eigen::Vector2d>& polygon);
std::vector<Eigen::Vector2d> FromIdl(const proto::Polygon2& polygon);
/// The task's IDL name ("position" | "pose"); an unknown name reads as "position".
std::string ToIdl(planning::TaskKind task);
planning::TaskKind FromIdl(const std::string& task);  // the only string-valued enum on the wire
ArmChainMsg FromIdl(const proto::ArmChain& idl);
proto::DenseMatrix ToIdl(const Eigen::MatrixXd& m);
Eigen::MatrixXd FromIdl(const proto::DenseMatrix& m);
SensorSample FromIdl(const proto::PointCloudSample& idl);
SensorSample FromIdl(const proto::RangeSample& idl);
SensorSample FromIdl(const proto::SkinSample& idl);
/// Runs the Walsh matcher: an error for malformed images or cameras.
Result<SensorSample> FromIdl(const proto::StereoSample& idl);
std::vector<uint8_t> ToIdl(const ByteString& bytes);
ByteString FromIdl(const std::vector<uint8_t>& octets);
proto::PointCloudSample ToIdl(const CloudSample& c, const std::string& sample_id, double stamp);
proto::RangeSample ToIdl(const SonarSample& r, const std::string& sample_id, double stamp);
proto::SkinSample ToIdl(const SkinRaySample& k, const std::string& sample_id, double stamp);

// The query messages whose IDL form is still hand-written (their JSON nests what the IDL
// flattens, or the reverse); the others come from their declared fields (detail/query_idl.h).
#define CAIRN_HAND_WRITTEN_IDL(Stem)              \
  proto::Stem ToIdl(const Stem##Msg& msg);        \
  Stem##Msg FromIdl(const proto::Stem& idl);
CAIRN_HAND_WRITTEN_IDL(MovingObstacle)
CAIRN_HAND_WRITTEN_IDL(StewartWorkspaceReply)
CAIRN_HAND_WRITTEN_IDL(SingularityReply)
CAIRN_HAND_WRITTEN_IDL(WorkspaceMapRequest)
CAIRN_HAND_WRITTEN_IDL(WorkspaceMapReply)
#undef CAIRN_HAND_WRITTEN_IDL

}  // namespace cairn::services::detail
