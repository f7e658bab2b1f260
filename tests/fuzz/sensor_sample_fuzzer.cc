#include <cstdio>
#include <cstdlib>
// Sensor samples as cairnd receives them on cairn/sensors/* (CDR), validated and accepted by an
// in-memory MapService exactly as the listener does (Hostile input, items 5 and 6). The first
// byte picks the topic.
#include <fastdds/rtps/common/SerializedPayload.h>

#include "cairn/services/detail/idl_conversions.h"
#include "cairn/services/map_service.h"
#include "fuzz/fuzz_support.h"

using namespace cairn::services;  // NOLINT

namespace {

template <typename PubSub, typename Idl>
bool Decode(const uint8_t* data, size_t size, Idl* out) {
  if (size == 0) return false;
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<uint32_t>(size);
  try {
    return type.deserialize(&payload, out);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static std::unique_ptr<MapService> map = [] {
    MapService::Options options;  // in memory: no log
    auto opened = MapService::Open(options);
    return opened ? std::move(*opened) : nullptr;
  }();
  std::optional<SensorSample> sample;
  switch (data[0] % 4) {
    case 0: {
      cairn::proto::PointCloudSample s;
      if (Decode<cairn::proto::PointCloudSamplePubSubType>(data + 1, size - 1, &s)) sample = detail::FromIdl(s);
      break;
    }
    case 1: {
      cairn::proto::RangeSample s;
      if (Decode<cairn::proto::RangeSamplePubSubType>(data + 1, size - 1, &s)) sample = detail::FromIdl(s);
      break;
    }
    case 2: {
      cairn::proto::SkinSample s;
      if (Decode<cairn::proto::SkinSamplePubSubType>(data + 1, size - 1, &s)) sample = detail::FromIdl(s);
      break;
    }
    default: {
      cairn::proto::StereoSample s;
      if (Decode<cairn::proto::StereoSamplePubSubType>(data + 1, size - 1, &s)) if (auto stereo = detail::FromIdl(s)) sample = std::move(*stereo);
      break;
    }
  }
  if (sample && sample->kind == SampleKind::kCloud && std::getenv("CAIRN_FUZZ_PRINT")) {
    std::fprintf(stderr, "cloud origin %.17g %.17g %.17g max_range %.17g, %zu points\n", sample->cloud.origin.x(),
                 sample->cloud.origin.y(), sample->cloud.origin.z(), sample->cloud.max_range, sample->cloud.points.size());
    for (const auto& p : sample->cloud.points) std::fprintf(stderr, "  %.9g %.9g %.9g\n", p.x(), p.y(), p.z());
  }
  if (sample) (void)map->Accept(std::move(*sample));
  return 0;
}
