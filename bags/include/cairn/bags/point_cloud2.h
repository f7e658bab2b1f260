#pragma once
// sensor_msgs/PointCloud2 decoding, shared by every bag format (ROS 1 and ROS 2 carry the same
// fields): x, y and z are found by name, FLOAT32 or FLOAT64, at any offset inside any
// point_step, rows padded to row_step, organized (height > 1) or not, either byte order.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cairn/common/result.h"

namespace cairn::bags {

/// sensor_msgs/PointField datatypes (the message's constants).
enum class PointFieldType : uint8_t {
  kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6, kFloat32 = 7, kFloat64 = 8
};

struct PointField {
  std::string name;
  uint32_t offset = 0;
  uint8_t datatype = 0;
  uint32_t count = 1;
};

/// A PointCloud2's layout and bytes as the message holds them (the bytes are not owned).
struct PointCloud2View {
  uint32_t height = 0, width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  uint32_t point_step = 0, row_step = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

/// The cloud's points in its own frame (p_SP_S), without the non-finite ones, which are counted.
struct DecodedCloud {
  std::vector<Eigen::Vector3d> p_S;
  int64_t nonfinite = 0;
};

/// Most points one cloud may declare (height x width); the data must hold them anyway.
constexpr uint64_t kMaxCloudPoints = 50'000'000;

/// Decodes `cloud`; an error names the layout fault (a missing or non-float x/y/z, a field past
/// point_step, rows longer than row_step, data shorter than height x row_step).
Result<DecodedCloud> DecodePointCloud2(const PointCloud2View& cloud);

}  // namespace cairn::bags
