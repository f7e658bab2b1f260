#include "cairn/services/ros2_params.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "cairn/geometry/polygon.h"  // FullPrecision

namespace cairn::services {
namespace {

// ROS 2 parameter files nest or dot their names ("sensor_model: {max_range: 5}" is
// "sensor_model.max_range"): both become dotted names here.
void Flatten(const YAML::Node& node, const std::string& prefix, std::map<std::string, YAML::Node>* out) {
  if (node.IsMap()) {
    for (const auto& kv : node) Flatten(kv.second, prefix + (prefix.empty() ? "" : ".") + kv.first.as<std::string>(), out);
  } else {
    (*out)[prefix] = node;
  }
}

// The ros__parameters of the node the file configures.
Result<YAML::Node> NodeParameters(const YAML::Node& root, const std::string& wanted, const std::string& origin) {
  if (!root.IsMap()) return Error{origin + ": not a ROS 2 parameter file (no `<node>: ros__parameters:` map)"};
  std::vector<std::string> nodes;
  for (const auto& kv : root)
    if (kv.second.IsMap() && kv.second["ros__parameters"]) nodes.push_back(kv.first.as<std::string>());
  if (nodes.empty()) return Error{origin + ": no node has ros__parameters"};
  std::string name = wanted;
  if (name.empty()) {
    if (nodes.size() == 1) name = nodes[0];
    for (const char* usual : {"octomap_server", "/octomap_server", "/**"})
      if (name.empty() && root[usual] && root[usual]["ros__parameters"]) name = usual;
  }
  if (name.empty() || !root[name] || !root[name]["ros__parameters"]) {
    std::string listed;
    for (const auto& n : nodes) listed += (listed.empty() ? "" : ", ") + n;
    return Error{origin + ": " + (wanted.empty() ? "several nodes (" + listed + "); name one with --ros2-node"
                                                 : "no node '" + wanted + "' (it has " + listed + ")")};
  }
  return root[name]["ros__parameters"];
}

struct Reader {
  const std::string& origin;
  std::map<std::string, YAML::Node> values;
  OctomapServerParams* out;

  Result<double> Number(const std::string& name) const {
    try {
      const double v = values.at(name).as<double>();
      if (!std::isfinite(v)) return Error{origin + ": " + name + " must be finite"};
      return v;
    } catch (const YAML::Exception&) {
      return Error{origin + ": " + name + " must be a number, got '" + values.at(name).Scalar() + "'"};
    }
  }
  Result<bool> Bool(const std::string& name) const {
    try {
      return values.at(name).as<bool>();
    } catch (const YAML::Exception&) {
      return Error{origin + ": " + name + " must be true or false, got '" + values.at(name).Scalar() + "'"};
    }
  }
  Result<std::string> Text(const std::string& name) const {
    if (!values.at(name).IsScalar()) return Error{origin + ": " + name + " must be a string"};
    return values.at(name).Scalar();
  }
  // A parameter Cairn does not act on, taken only at the value that means what Cairn does.
  Status Only(const std::string& name, bool wanted, const std::string& why) const {
    auto v = Bool(name);
    if (!v) return Error{v.message()};
    if (*v != wanted) return Error{origin + ": " + name + ": " + (*v ? "true" : "false") + " is not supported: " + why};
    return Status();
  }
  Status OnlyNumber(const std::string& name, double wanted, double tolerance, const std::string& why) const {
    auto v = Number(name);
    if (!v) return Error{v.message()};
    if (std::abs(*v - wanted) > tolerance)
      return Error{origin + ": " + name + ": " + geometry::FullPrecision(*v) + " is not supported: " + why};
    return Status();
  }
};

// Reads parameter `name` into `into` with `read` (Reader::Number, Text or Bool).
template <typename T, typename Read>
Status Into(const Reader& r, const std::string& name, Read read, T* into) {
  auto v = (r.*read)(name);
  if (!v) return Error{v.message()};
  *into = *v;
  return Status();
}

Status Apply(const Reader& r, const std::string& name) {
  auto& b = r.out->bridge;
  const auto number = [&](double* into) { return Into(r, name, &Reader::Number, into); };
  const auto text = [&](std::string* into) { return Into(r, name, &Reader::Text, into); };
  const auto boolean = [&](bool* into) { return Into(r, name, &Reader::Bool, into); };
  if (name == "resolution") {
    double v = 0;
    CAIRN_RETURN_IF_ERROR(number(&v));
    if (!(v > 0)) return Error{r.origin + ": resolution must be > 0 m"};
    r.out->resolution = v;
    return Status();
  }
  if (name == "frame_id") return text(&b.frame_id);
  if (name == "sensor_model.max_range") return number(&b.max_range);
  if (name == "pointcloud_min_z") return number(&b.min_z);
  if (name == "pointcloud_max_z") return number(&b.max_z);
  if (name == "occupancy_min_z") return number(&b.occupancy_min_z);
  if (name == "occupancy_max_z") return number(&b.occupancy_max_z);
  if (name == "latch") return boolean(&b.latch);
  if (name == "sensor_model.hit") return number(&b.sensor_model.prob_hit);
  if (name == "sensor_model.miss") return number(&b.sensor_model.prob_miss);
  if (name == "sensor_model.min") return number(&b.sensor_model.clamp_min);
  if (name == "sensor_model.max") return number(&b.sensor_model.clamp_max);
  if (name == "filter_ground_plane") return boolean(&b.filter_ground);
  if (name == "base_frame_id") return text(&b.base_frame);
  if (name == "ground_filter.distance") return number(&b.ground.distance);
  if (name == "ground_filter.angle") return number(&b.ground.angle);
  if (name == "ground_filter.plane_distance") return number(&b.ground.plane_distance);
  if (name == "filter_speckles") return boolean(&b.filter_speckles);
  if (name == "publish_free_space") return r.Only(name, false, "cairnd publishes no free_cells_vis_array");
  if (name == "incremental_2D_projection")
    return r.Only(name, false, "/projected_map is projected whole at every publication");
  if (name == "compress_map") return r.Only(name, true, "cairnd's maps are always pruned");
  if (name == "height_map") return r.Only(name, true, "the markers are always coloured by height");
  if (name == "colored_map") return r.Only(name, false, "cairnd's maps carry no colour");
  if (name == "max_depth") return r.OnlyNumber(name, 16, 0, "cairnd publishes the tree at full depth (16)");
  if (name == "color_factor") return r.OnlyNumber(name, 0.8, 1e-9, "the height colours use octomap_server's 0.8");
  // Colours cairnd does not use, and ROS 2's clock.
  static const char* const kInert[] = {"color.r", "color.g", "color.b", "color.a",
                                       "color_free.r", "color_free.g", "color_free.b", "color_free.a",
                                       "use_sim_time"};
  for (const char* inert : kInert)
    if (name == inert) {
      r.out->notes.push_back(name + " has no effect in cairnd (as in octomap_server without coloured maps; cairnd "
                             "stamps maps with their data's time)");
      return Status();
    }
  return Error{r.origin + ": unknown octomap_server parameter '" + name + "'"};
}

}  // namespace

Result<OctomapServerParams> ParseOctomapServerParams(const std::string& yaml, const Ros2BridgeOptions& base,
                                                     const std::string& node, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    return Error{origin + ": not YAML: " + e.what()};
  }
  auto params = NodeParameters(root, node, origin);
  if (!params) return Error{params.message()};
  OctomapServerParams out;
  out.bridge = base;
  Reader r{origin, {}, &out};
  Flatten(*params, "", &r.values);
  for (const auto& [name, value] : r.values) CAIRN_RETURN_IF_ERROR(Apply(r, name));
  if (const std::string bad = CheckRos2BridgeOptions(out.bridge); !bad.empty()) return Error{origin + ": " + bad};
  return out;
}

Result<OctomapServerParams> ReadOctomapServerParams(const std::string& path, const Ros2BridgeOptions& base,
                                                    const std::string& node) {
  std::ifstream f(path);
  if (!f) return Error{"cannot read " + path};
  std::ostringstream text;
  text << f.rdbuf();
  return ParseOctomapServerParams(text.str(), base, node, path);
}

}  // namespace cairn::services
