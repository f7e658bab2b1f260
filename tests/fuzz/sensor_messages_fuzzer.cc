// The ROS sensor-message decoders (bags/): arbitrary PointCloud2 layouts over arbitrary bytes, and
// LaserScans and Ranges of arbitrary numbers. Each must decode or refuse; a decoded cloud never
// holds more points than it declares, nor a non-finite one; a decoded Range is a cone the
// ultrasonic model takes.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "cairn/bags/laser_scan.h"
#include "cairn/bags/point_cloud2.h"
#include "cairn/bags/range.h"

#include <cmath>

namespace {

// Reads fixed-size values off the front of the input (zeros once it runs out).
struct Take {
  const uint8_t* p;
  size_t n;
  template <typename T>
  T Get() {
    T v{};
    const size_t k = n < sizeof v ? n : sizeof v;
    std::memcpy(&v, p, k);
    p += k, n -= k;
    return v;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Take in{data, size};
  const uint8_t which = in.Get<uint8_t>();
  if (which % 3 == 2) {
    cairn::bags::RangeView v;
    v.field_of_view = in.Get<float>();
    v.min_range = in.Get<float>();
    v.max_range = in.Get<float>();
    v.range = in.Get<float>();
    auto cone = cairn::bags::DecodeRange(v);
    if (cone && !(std::isfinite(cone->range) && cone->range >= 0 && cone->range <= cone->max_range &&
                  std::isfinite(cone->max_range) && cone->half_angle > 0 && cone->half_angle < M_PI / 2))
      __builtin_trap();
  } else if (which % 3 == 0) {
    cairn::bags::PointCloud2View c;
    c.height = in.Get<uint16_t>();  // 16 bits: a declared size is checked against the data anyway
    c.width = in.Get<uint16_t>();
    c.point_step = in.Get<uint16_t>();
    c.row_step = in.Get<uint32_t>();
    c.is_bigendian = in.Get<uint8_t>() & 1;
    const int fields = in.Get<uint8_t>() % 6;
    static const char* kNames[] = {"x", "y", "z", "intensity"};
    for (int f = 0; f < fields; ++f) {
      cairn::bags::PointField field;
      field.name = kNames[in.Get<uint8_t>() % 4];
      field.offset = in.Get<uint16_t>();
      field.datatype = in.Get<uint8_t>() % 10;
      c.fields.push_back(field);
    }
    c.data = in.p, c.size = in.n;
    auto cloud = cairn::bags::DecodePointCloud2(c);
    if (cloud) {
      if (cloud->p_S.size() + static_cast<size_t>(cloud->nonfinite) != size_t{c.height} * c.width) __builtin_trap();
      for (const auto& p : cloud->p_S)
        if (!p.allFinite()) __builtin_trap();
    }
  } else {
    cairn::bags::LaserScanView s;
    s.angle_min = in.Get<float>();
    s.angle_increment = in.Get<float>();
    s.range_min = in.Get<float>();
    s.range_max = in.Get<float>();
    std::vector<float> ranges(in.n / sizeof(float));
    if (!ranges.empty()) std::memcpy(ranges.data(), in.p, ranges.size() * sizeof(float));
    s.ranges = ranges.data(), s.count = ranges.size();
    auto scan = cairn::bags::DecodeLaserScan(s);
    if (scan) {
      if (scan->p_S.size() + static_cast<size_t>(scan->invalid) != s.count) __builtin_trap();
      for (const auto& p : scan->p_S)
        if (!p.allFinite()) __builtin_trap();
    }
  }
  return 0;
}
