#include "ros2_messages.h"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <memory>

namespace cairn::bags::detail {
namespace {

namespace cdr = eprosima::fastcdr;

// A Cdr over a message's bytes, its encapsulation read (it sets the byte order).
struct Stream {
  Stream(const uint8_t* data, size_t size)
      : buffer(reinterpret_cast<char*>(const_cast<uint8_t*>(data)), size),
        in(buffer, cdr::Cdr::DEFAULT_ENDIAN, cdr::Cdr::DDS_CDR),
        size(size) {
    in.read_encapsulation();
  }
  size_t Left() const { return size - in.getSerializedDataLength(); }
  // A sequence's length, no more than the bytes left allow at `element` bytes each.
  uint32_t Length(size_t element, const char* what) {
    uint32_t n;
    in.deserialize(n);
    if (element > 0 && n > Left() / element)
      throw std::runtime_error(std::string(what) + " declares " + std::to_string(n) + " elements; " +
                               std::to_string(Left()) + " bytes are left");
    return n;
  }
  Ros2Header Header() {
    Ros2Header h;
    in.deserialize(h.sec);
    in.deserialize(h.nanosec);
    in.deserialize(h.frame_id);
    return h;
  }
  cdr::FastBuffer buffer;
  cdr::Cdr in;
  size_t size;
};

template <typename F>
auto Guarded(const char* type, F f) -> decltype(f()) {
  try {
    return f();
  } catch (const cdr::exception::Exception& e) {
    return Error{std::string(type) + ": the CDR bytes end early (" + e.what() + ")"};
  } catch (const std::exception& e) {
    return Error{std::string(type) + ": " + e.what()};
  }
}

}  // namespace

Result<Ros2Cloud> DecodeRos2PointCloud2(const uint8_t* data, size_t size) {
  return Guarded("sensor_msgs/msg/PointCloud2", [&]() -> Result<Ros2Cloud> {
    Stream s(data, size);
    Ros2Cloud c;
    c.header = s.Header();
    s.in.deserialize(c.view.height);
    s.in.deserialize(c.view.width);
    const uint32_t fields = s.Length(9, "fields");  // a field: name (4+), offset 4, datatype 1
    for (uint32_t i = 0; i < fields; ++i) {
      PointField f;
      s.in.deserialize(f.name);
      s.in.deserialize(f.offset);
      s.in.deserialize(f.datatype);
      s.in.deserialize(f.count);
      c.view.fields.push_back(std::move(f));
    }
    s.in.deserialize(c.view.is_bigendian);
    s.in.deserialize(c.view.point_step);
    s.in.deserialize(c.view.row_step);
    const uint32_t n = s.Length(1, "data");
    c.bytes.resize(n);
    if (n > 0) s.in.deserializeArray(c.bytes.data(), n);
    c.view.data = c.bytes.data(), c.view.size = c.bytes.size();
    return c;
  });
}

Result<Ros2Scan> DecodeRos2LaserScan(const uint8_t* data, size_t size) {
  return Guarded("sensor_msgs/msg/LaserScan", [&]() -> Result<Ros2Scan> {
    Stream s(data, size);
    Ros2Scan scan;
    scan.header = s.Header();
    float angle_max, time_increment, scan_time;
    s.in.deserialize(scan.view.angle_min);
    s.in.deserialize(angle_max);
    s.in.deserialize(scan.view.angle_increment);
    s.in.deserialize(time_increment);
    s.in.deserialize(scan_time);
    s.in.deserialize(scan.view.range_min);
    s.in.deserialize(scan.view.range_max);
    const uint32_t n = s.Length(4, "ranges");
    scan.ranges.resize(n);
    if (n > 0) s.in.deserializeArray(scan.ranges.data(), n);
    scan.view.ranges = scan.ranges.data(), scan.view.count = scan.ranges.size();
    return scan;
  });
}

Result<Ros2Range> DecodeRos2Range(const uint8_t* data, size_t size) {
  return Guarded("sensor_msgs/msg/Range", [&]() -> Result<Ros2Range> {
    Stream s(data, size);
    Ros2Range r;
    r.header = s.Header();
    uint8_t radiation_type;  // ULTRASOUND or INFRARED: one cone model for both
    s.in.deserialize(radiation_type);
    s.in.deserialize(r.view.field_of_view);
    s.in.deserialize(r.view.min_range);
    s.in.deserialize(r.view.max_range);
    s.in.deserialize(r.view.range);
    return r;  // a later distro's trailing `variance` is not read
  });
}

Result<std::vector<geometry_msgs::TransformStamped>> DecodeRos2TfMessage(const uint8_t* data, size_t size) {
  return Guarded("tf2_msgs/msg/TFMessage", [&]() -> Result<std::vector<geometry_msgs::TransformStamped>> {
    Stream s(data, size);
    const uint32_t n = s.Length(64, "transforms");  // a transform: 7 doubles and more
    std::vector<geometry_msgs::TransformStamped> out(n);
    for (auto& t : out) {
      const Ros2Header h = s.Header();
      // Out of ROS 1 time's range: stamp 0, which SetTransform refuses.
      const bool in_range = h.sec >= 0 && h.nanosec < 1000000000u;
      t.header.stamp.sec = in_range ? static_cast<uint32_t>(h.sec) : 0;
      t.header.stamp.nsec = in_range ? h.nanosec : 0;
      t.header.frame_id = h.frame_id;
      s.in.deserialize(t.child_frame_id);
      s.in.deserialize(t.transform.translation.x);
      s.in.deserialize(t.transform.translation.y);
      s.in.deserialize(t.transform.translation.z);
      s.in.deserialize(t.transform.rotation.x);
      s.in.deserialize(t.transform.rotation.y);
      s.in.deserialize(t.transform.rotation.z);
      s.in.deserialize(t.transform.rotation.w);
    }
    return out;
  });
}

}  // namespace cairn::bags::detail
