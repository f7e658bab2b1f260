#include "ros2_map_messages.h"

#include <algorithm>
#include <cmath>

#include "cairn/perception/map_display.h"

namespace cairn::services::ros2 {
namespace {

namespace om = ::octomap_msgs::msg::dds_;
namespace vm = ::visualization_msgs::msg::dds_;

template <typename Header>
void Fill(Header& out, const MapHeader& h) {
  out.stamp().sec(h.sec);
  out.stamp().nanosec(h.nanosec);
  out.frame_id(h.frame_id);
}

// The .bt / .ot stream's data part (after the header's "data" line).
std::vector<char> DataPart(const std::string& stream) {
  const size_t at = stream.find("\ndata\n");
  if (at == std::string::npos) return {};
  return std::vector<char>(stream.begin() + static_cast<std::ptrdiff_t>(at + 6), stream.end());
}

// octomap_server colours a cube by 1 - (its height over the map's z extent), scaled by
// colorFactor 0.8 (so the lowest cubes are not the same red as the highest).
constexpr double kColorFactor = 0.8;

}  // namespace

namespace {
// octomap_msgs' binaryMapToMsg / fullMapToMsg: what differs between them is `binary` and the data.
om::Octomap_ OctomapMessage(const perception::WorldModel& map, const MapHeader& h, bool binary,
                            std::vector<char> data) {
  om::Octomap_ out;
  Fill(out.header(), h);
  out.binary(binary);
  out.id("OcTree");
  out.resolution(map.resolution());
  out.data(std::move(data));
  return out;
}
}  // namespace

om::Octomap_ BinaryMapMessage(const perception::WorldModel& map, const MapHeader& h) {
  return OctomapMessage(map, h, true, DataPart(map.BinaryBytes()));
}

om::Octomap_ FullMapMessage(const perception::WorldModel& map, const MapHeader& h) {
  const std::string data = map.FullData();
  return OctomapMessage(map, h, false, std::vector<char>(data.begin(), data.end()));
}

::std_msgs::msg::dds_::ColorRGBA_ HeightColor(double h) {
  // HSV (h, 1, 1) to RGB, the sextant's falling or rising channel as f.
  h -= std::floor(h);
  h *= 6;
  const int i = static_cast<int>(std::floor(h));
  double f = h - i;
  if (!(i & 1)) f = 1 - f;
  const float v = 1, m = 0, n = static_cast<float>(1 - f);
  ::std_msgs::msg::dds_::ColorRGBA_ c;
  c.a(1);
  const auto set = [&](float r, float g, float b) { c.r(r), c.g(g), c.b(b); };
  switch (i) {
    case 6:
    case 0: set(v, n, m); break;
    case 1: set(n, v, m); break;
    case 2: set(m, v, n); break;
    case 3: set(m, n, v); break;
    case 4: set(n, m, v); break;
    default: set(v, m, n); break;
  }
  return c;
}

DisplayMessages DisplayMessagesOf(const perception::WorldModel& map, const MapHeader& h, double min_z, double max_z,
                                  bool filter_speckles) {
  const perception::MapDisplay d = perception::DisplayOf(map, min_z, max_z, filter_speckles);
  DisplayMessages out;
  auto& grid = out.projected;
  Fill(grid.header(), h);
  grid.info().map_load_time().sec(h.sec);
  grid.info().map_load_time().nanosec(h.nanosec);
  grid.info().resolution(static_cast<float>(d.projected.resolution));
  grid.info().width(static_cast<uint32_t>(d.projected.width));
  grid.info().height(static_cast<uint32_t>(d.projected.height));
  grid.info().origin().position().x(d.projected.x0);
  grid.info().origin().position().y(d.projected.y0);
  grid.info().origin().orientation().w(1);
  grid.data(std::vector<char>(d.projected.data.begin(), d.projected.data.end()));

  const double span = d.max_z - d.min_z;
  for (int depth = 0; depth <= 16; ++depth) {
    vm::Marker_ m;
    Fill(m.header(), h);
    m.ns("map");
    m.id(depth);
    m.type(6);  // CUBE_LIST
    const auto& centres = d.occupied_by_depth[static_cast<size_t>(depth)];
    m.action(centres.empty() ? 2 : 0);  // DELETE : ADD
    m.pose().orientation().w(1);
    const double size = map.resolution() * std::ldexp(1.0, 16 - depth);
    m.scale().x(size), m.scale().y(size), m.scale().z(size);
    m.color().a(1);
    m.points().reserve(centres.size());
    m.colors().reserve(centres.size());
    for (const auto& c : centres) {
      ::geometry_msgs::msg::dds_::Point_ p;
      p.x(c.x()), p.y(c.y()), p.z(c.z());
      m.points().push_back(p);
      const double t = span > 0 ? std::clamp((c.z() - d.min_z) / span, 0.0, 1.0) : 0.0;
      m.colors().push_back(HeightColor((1 - t) * kColorFactor));
    }
    out.occupied.markers().push_back(std::move(m));
  }
  return out;
}

}  // namespace cairn::services::ros2
