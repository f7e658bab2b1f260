#pragma once
// Internal: Fast DDS participant and QoS set-up (docs/design.md, "DDS profiles").
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "cairn/services/dds_config.h"

namespace cairn::services::detail {

eprosima::fastdds::dds::DomainParticipantQos MakeParticipantQos(const DdsConfig& config);

/// Reliable, volatile request/reply endpoints.
eprosima::fastdds::dds::DataWriterQos RequestReplyWriterQos();
eprosima::fastdds::dds::DataReaderQos RequestReplyReaderQos();
/// Reliable, transient-local, one sample per key.
eprosima::fastdds::dds::DataWriterQos WorldStateWriterQos();
eprosima::fastdds::dds::DataReaderQos WorldStateReaderQos();

}  // namespace cairn::services::detail
