#pragma once
// octomap_server's ROS 2 parameter file, read by `cairnd --ros2 --ros2-params FILE` (docs/ros.md,
// the migration table): the YAML a launch file passes to octomap_server_node, nested or dotted
// keys, under `<node>: ros__parameters:`. Every parameter octomap_server knows is either honoured
// with its meaning (resolution, frame_id, sensor_model.*, pointcloud_{min,max}_z,
// occupancy_{min,max}_z, latch, filter_speckles, filter_ground_plane, base_frame_id,
// ground_filter.*) or, where Cairn does something else, accepted only at the value
// that means what Cairn does and otherwise refused with the reason: nothing is ignored silently.
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/services/ros2_bridge.h"

namespace cairn::services {

struct OctomapServerParams {
  Ros2BridgeOptions bridge;           // the options the file sets, over the ones passed in
  std::optional<double> resolution;   // [m] the map's voxel size, when the file sets it
  std::vector<std::string> notes;     // how parameters were read (logged at start)
};

/// Reads `path` (node `node`, or the only node, or "octomap_server" / "/**" among several) over
/// `base`. An error names the parameter, its value and why it cannot be honoured.
Result<OctomapServerParams> ReadOctomapServerParams(const std::string& path, const Ros2BridgeOptions& base,
                                                    const std::string& node = "");
/// The same from the YAML text itself (`origin` names it in messages).
Result<OctomapServerParams> ParseOctomapServerParams(const std::string& yaml, const Ros2BridgeOptions& base,
                                                     const std::string& node = "",
                                                     const std::string& origin = "the parameter file");

}  // namespace cairn::services
