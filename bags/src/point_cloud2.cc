#include "cairn/bags/point_cloud2.h"

#include <cmath>
#include <cstring>

namespace cairn::bags {
namespace {

struct Coordinate {
  uint32_t offset = 0;
  bool is_double = false;
};

Result<Coordinate> FindCoordinate(const PointCloud2View& c, const std::string& name) {
  for (const auto& f : c.fields) {
    if (f.name != name) continue;
    const auto type = static_cast<PointFieldType>(f.datatype);
    if (type != PointFieldType::kFloat32 && type != PointFieldType::kFloat64)
      return Error{"PointCloud2 field '" + name + "' has datatype " + std::to_string(f.datatype) +
                   "; only FLOAT32 (7) and FLOAT64 (8) coordinates are read"};
    const uint32_t bytes = type == PointFieldType::kFloat64 ? 8 : 4;
    if (uint64_t{f.offset} + bytes > c.point_step)
      return Error{"PointCloud2 field '" + name + "' at offset " + std::to_string(f.offset) + " (" +
                   std::to_string(bytes) + " bytes) runs past point_step " + std::to_string(c.point_step)};
    return Coordinate{f.offset, type == PointFieldType::kFloat64};
  }
  return Error{"PointCloud2 has no field '" + name + "'"};
}

// A `Value` stored at `p` as the bits of `Bits`, byte-swapped first when the cloud's order is not ours.
template <typename Value, typename Bits>
Value Load(const uint8_t* p, bool swap) {
  static_assert(sizeof(Value) == sizeof(Bits));
  Bits bits;
  std::memcpy(&bits, p, sizeof bits);
  if (swap) {
    if constexpr (sizeof(Bits) == 8) bits = __builtin_bswap64(bits);
    else bits = __builtin_bswap32(bits);
  }
  Value v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

// One coordinate of the point at `p`, in the cloud's byte order.
double Read(const uint8_t* p, const Coordinate& c, bool swap) {
  return c.is_double ? Load<double, uint64_t>(p + c.offset, swap) : Load<float, uint32_t>(p + c.offset, swap);
}

}  // namespace

Result<DecodedCloud> DecodePointCloud2(const PointCloud2View& c) {
  const auto x = FindCoordinate(c, "x"), y = FindCoordinate(c, "y"), z = FindCoordinate(c, "z");
  for (const auto* axis : {&x, &y, &z})
    if (!*axis) return axis->error();
  const uint64_t points = uint64_t{c.height} * c.width;
  if (points > kMaxCloudPoints)
    return Error{"PointCloud2 declares " + std::to_string(c.height) + " x " + std::to_string(c.width) +
                 " points, more than " + std::to_string(kMaxCloudPoints)};
  if (uint64_t{c.width} * c.point_step > c.row_step)
    return Error{"PointCloud2 rows of " + std::to_string(c.width) + " points x point_step " +
                 std::to_string(c.point_step) + " do not fit row_step " + std::to_string(c.row_step)};
  if (uint64_t{c.height} * c.row_step > c.size)
    return Error{"PointCloud2 data holds " + std::to_string(c.size) + " bytes; height " + std::to_string(c.height) +
                 " x row_step " + std::to_string(c.row_step) + " needs " +
                 std::to_string(uint64_t{c.height} * c.row_step)};
  const bool swap = c.is_bigendian != (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__);
  DecodedCloud out;
  out.p_S.reserve(points);
  for (uint32_t row = 0; row < c.height; ++row) {
    const uint8_t* r = c.data + size_t{row} * c.row_step;
    for (uint32_t col = 0; col < c.width; ++col) {
      const uint8_t* p = r + size_t{col} * c.point_step;
      const Eigen::Vector3d v(Read(p, *x, swap), Read(p, *y, swap), Read(p, *z, swap));
      if (v.allFinite())
        out.p_S.push_back(v);
      else
        ++out.nonfinite;
    }
  }
  return out;
}

}  // namespace cairn::bags
