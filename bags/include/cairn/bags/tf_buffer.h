#pragma once
// The transforms of live topics (/tf, /tf_static) for placing samples as the bag readers place
// them: the same tf2::BufferCore and the same lookup (detail/placement), so a sample gets the pose
// a bag of the same messages would give it — linear + slerp between neighbouring /tf samples,
// chained through /tf_static, never extrapolated. Thread-safe (tf2::BufferCore locks).
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cairn/bags/bag.h"
#include "cairn/bags/range.h"
#include "cairn/common/result.h"

namespace cairn::bags {

/// One transform parent <- child at a stamp, as a TransformStamped carries it.
struct StampedTransform {
  std::string parent, child;
  int32_t sec = 0;
  uint32_t nanosec = 0;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

class TfBuffer {
 public:
  /// Keeps `cache_seconds` of /tf history (tf2's cache time).
  explicit TfBuffer(double cache_seconds = 10);
  ~TfBuffer();
  TfBuffer(const TfBuffer&) = delete;
  TfBuffer& operator=(const TfBuffer&) = delete;

  /// False when tf2 refuses it (a non-finite or non-unit rotation, an empty frame, a stamp out of
  /// ROS time's range, stamp 0 on /tf).
  bool Add(const StampedTransform& t, bool is_static);
  /// X_WS at the stamp (interpolated; up to `tolerance` s past the newest, that one), or why not.
  /// A frame ID's leading '/' (ROS 1's) is dropped.
  Result<Eigen::Isometry3d> Lookup(const std::string& W, std::string S, int32_t sec, uint32_t nanosec,
                                   double tolerance = 0) const;
  /// A sample (points in its frame S, or a Range cone) placed in W exactly as the bag readers
  /// place it (options' tolerance and z band; r counts what was dropped or skipped, with the
  /// reason): the placed sample, or nullopt when it could not be placed (r->skipped says why).
  std::optional<PlacedScan> Place(const std::string& topic, const std::string& W, std::string S, int32_t sec,
                                  uint32_t nanosec, const std::vector<Eigen::Vector3d>& p_S, double max_range,
                                  const BagOptions& options, TopicReport* r, const DecodedRange* cone = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn::bags
