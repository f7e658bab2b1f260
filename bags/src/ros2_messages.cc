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
  // Members in the order the message declares them.
  template <typename... T>
  void Read(T&... members) {
    (in.deserialize(members), ...);
  }
  // A sequence of `element`-byte values into `out`, its length checked against the bytes left.
  template <typename T>
  void ReadSequence(std::vector<T>* out, const char* what) {
    out->resize(Length(sizeof(T), what));
    if (!out->empty()) in.deserializeArray(out->data(), out->size());
  }
  Ros2Header Header() {
    Ros2Header h;
    Read(h.sec, h.nanosec, h.frame_id);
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

// A message that starts with a std_msgs/Header: `body(stream, message)` reads the rest.
template <typename T, typename F>
Result<T> DecodeStamped(const char* type, const uint8_t* data, size_t size, F body) {
  return Guarded(type, [&]() -> Result<T> {
    Stream s(data, size);
    T message;
    message.header = s.Header();
    body(s, message);
    return message;
  });
}

}  // namespace

Result<Ros2Cloud> DecodeRos2PointCloud2(const uint8_t* data, size_t size) {
  return DecodeStamped<Ros2Cloud>("sensor_msgs/msg/PointCloud2", data, size, [](Stream& s, Ros2Cloud& c) {
    s.Read(c.view.height, c.view.width);
    const uint32_t fields = s.Length(9, "fields");  // a field: name (4+), offset 4, datatype 1
    for (uint32_t i = 0; i < fields; ++i) {
      PointField f;
      s.Read(f.name, f.offset, f.datatype, f.count);
      c.view.fields.push_back(std::move(f));
    }
    s.Read(c.view.is_bigendian, c.view.point_step, c.view.row_step);
    s.ReadSequence(&c.bytes, "data");
    c.view.data = c.bytes.data(), c.view.size = c.bytes.size();
  });
}

Result<Ros2Scan> DecodeRos2LaserScan(const uint8_t* data, size_t size) {
  return DecodeStamped<Ros2Scan>("sensor_msgs/msg/LaserScan", data, size, [](Stream& s, Ros2Scan& scan) {
    float angle_max, time_increment, scan_time;
    s.Read(scan.view.angle_min, angle_max, scan.view.angle_increment, time_increment, scan_time, scan.view.range_min,
           scan.view.range_max);
    s.ReadSequence(&scan.ranges, "ranges");
    scan.view.ranges = scan.ranges.data(), scan.view.count = scan.ranges.size();
  });
}

Result<Ros2Range> DecodeRos2Range(const uint8_t* data, size_t size) {
  return DecodeStamped<Ros2Range>("sensor_msgs/msg/Range", data, size, [](Stream& s, Ros2Range& r) {
    uint8_t radiation_type;  // ULTRASOUND or INFRARED: one cone model for both
    s.Read(radiation_type, r.view.field_of_view, r.view.min_range, r.view.max_range, r.view.range);
  });  // a later distro's trailing `variance` is not read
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
      auto& p = t.transform.translation;
      auto& q = t.transform.rotation;
      s.Read(t.child_frame_id, p.x, p.y, p.z, q.x, q.y, q.z, q.w);
    }
    return out;
  });
}

}  // namespace cairn::bags::detail
