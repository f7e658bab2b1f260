#pragma once
// Internal: Fast DDS participant set-up and IDL <-> message conversions.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "cairn/proto/cairnPubSubTypes.h"
#include "cairn/services/dds_config.h"
#include "cairn/services/messages.h"
#include "cairn/services/stewart_messages.h"
#include "cairn/services/tracking_messages.h"

namespace cairn::services::detail {

eprosima::fastdds::dds::DomainParticipantQos MakeParticipantQos(const DdsConfig& config);

/// Reliable, volatile request/reply endpoints.
eprosima::fastdds::dds::DataWriterQos RequestReplyWriterQos();
eprosima::fastdds::dds::DataReaderQos RequestReplyReaderQos();
/// Reliable, transient-local, one sample per key.
eprosima::fastdds::dds::DataWriterQos WorldStateWriterQos();
eprosima::fastdds::dds::DataReaderQos WorldStateReaderQos();

proto::Vec3 ToIdl(const Eigen::Vector3d& v);
Eigen::Vector3d FromIdl(const proto::Vec3& v);
proto::QueryStatus ToIdl(QueryStatus status);
QueryStatus FromIdl(proto::QueryStatus status);

proto::PathRequest ToIdl(const PathRequestMsg& msg);
PathRequestMsg FromIdl(const proto::PathRequest& idl);
proto::PathReply ToIdl(const PathReplyMsg& msg);
PathReplyMsg FromIdl(const proto::PathReply& idl);
std::vector<proto::Polygon2> ToIdl(const std::vector<geometry::Ring>& craters);
std::vector<geometry::Ring> FromIdl(const std::vector<proto::Polygon2>& polygons);

proto::StewartCheckRequest ToIdl(const StewartCheckRequestMsg& msg);
StewartCheckRequestMsg FromIdl(const proto::StewartCheckRequest& idl);
proto::StewartCheckReply ToIdl(const StewartCheckReplyMsg& msg);
StewartCheckReplyMsg FromIdl(const proto::StewartCheckReply& idl);
proto::StewartFkRequest ToIdl(const StewartFkRequestMsg& msg);
StewartFkRequestMsg FromIdl(const proto::StewartFkRequest& idl);
proto::StewartFkReply ToIdl(const StewartFkReplyMsg& msg);
StewartFkReplyMsg FromIdl(const proto::StewartFkReply& idl);
proto::StewartCalibrateRequest ToIdl(const StewartCalibrateRequestMsg& msg);
StewartCalibrateRequestMsg FromIdl(const proto::StewartCalibrateRequest& idl);
proto::StewartCalibrateReply ToIdl(const StewartCalibrateReplyMsg& msg);
StewartCalibrateReplyMsg FromIdl(const proto::StewartCalibrateReply& idl);
proto::StewartWorkspaceRequest ToIdl(const StewartWorkspaceRequestMsg& msg);
StewartWorkspaceRequestMsg FromIdl(const proto::StewartWorkspaceRequest& idl);
proto::StewartWorkspaceReply ToIdl(const StewartWorkspaceReplyMsg& msg);
StewartWorkspaceReplyMsg FromIdl(const proto::StewartWorkspaceReply& idl);
proto::ArcLengthRequest ToIdl(const ArcLengthRequestMsg& msg);
ArcLengthRequestMsg FromIdl(const proto::ArcLengthRequest& idl);
proto::ArcLengthReply ToIdl(const ArcLengthReplyMsg& msg);
ArcLengthReplyMsg FromIdl(const proto::ArcLengthReply& idl);
proto::PredictRequest ToIdl(const PredictRequestMsg& msg);
PredictRequestMsg FromIdl(const proto::PredictRequest& idl);
proto::PredictReply ToIdl(const PredictReplyMsg& msg);
PredictReplyMsg FromIdl(const proto::PredictReply& idl);
proto::InterceptRequest ToIdl(const InterceptRequestMsg& msg);
InterceptRequestMsg FromIdl(const proto::InterceptRequest& idl);
proto::InterceptReply ToIdl(const InterceptReplyMsg& msg);
InterceptReplyMsg FromIdl(const proto::InterceptReply& idl);

}  // namespace cairn::services::detail
