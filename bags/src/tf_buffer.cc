#include "cairn/bags/tf_buffer.h"

#include <geometry_msgs/TransformStamped.h>
#include <tf2/buffer_core.h>

#include "placement.h"

namespace cairn::bags {

struct TfBuffer::Impl {
  explicit Impl(double cache_seconds) : tf(ros::Duration(cache_seconds)) {}
  tf2::BufferCore tf;
};

TfBuffer::TfBuffer(double cache_seconds) : impl_(std::make_unique<Impl>(cache_seconds)) {}
TfBuffer::~TfBuffer() = default;

bool TfBuffer::Add(const StampedTransform& t, bool is_static) {
  ros::Time stamp;
  if (!detail::StampOf(t.sec, t.nanosec, &stamp)) return false;
  geometry_msgs::TransformStamped m;
  m.header.stamp = stamp;
  m.header.frame_id = t.parent;
  m.child_frame_id = t.child;
  m.transform.translation.x = t.translation.x();
  m.transform.translation.y = t.translation.y();
  m.transform.translation.z = t.translation.z();
  m.transform.rotation.x = t.rotation.x();
  m.transform.rotation.y = t.rotation.y();
  m.transform.rotation.z = t.rotation.z();
  m.transform.rotation.w = t.rotation.w();
  return detail::SetTransform(&impl_->tf, m, is_static);
}

Result<Eigen::Isometry3d> TfBuffer::Lookup(const std::string& W, std::string S, int32_t sec, uint32_t nanosec,
                                           double tolerance) const {
  ros::Time stamp;
  if (!detail::StampOf(sec, nanosec, &stamp)) return Error{"header.stamp out of range"};
  CAIRN_RETURN_IF_ERROR(detail::CheckHeader(stamp, &S));
  return detail::Lookup(impl_->tf, W, S, stamp, tolerance);
}

std::optional<PlacedScan> TfBuffer::Place(const std::string& topic, const std::string& W, std::string S, int32_t sec,
                                          uint32_t nanosec, const std::vector<Eigen::Vector3d>& p_S, double max_range,
                                          const BagOptions& options, TopicReport* r, const DecodedRange* cone) const {
  ros::Time stamp;
  if (!detail::StampOf(sec, nanosec, &stamp)) return ++r->skipped["header.stamp out of range"], std::nullopt;
  if (Status h = detail::CheckHeader(stamp, &S); !h.ok()) return ++r->skipped[h.message()], std::nullopt;
  std::optional<PlacedScan> placed;
  const Status kept = detail::Place(impl_->tf, W, options, topic, S, stamp, p_S, max_range, r,
                                    [&](const PlacedScan& s) {
                                      placed = s;
                                      return Status();
                                    },
                                    cone);
  static_cast<void>(kept);  // the sink above never refuses
  return placed;
}

}  // namespace cairn::bags
