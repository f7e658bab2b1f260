#pragma once
// Files for arm dexterity maps: a PNG heat map with the singular curves drawn (like 2B/2 Fig. 5
// and Fig. 3 together), the grid as CSV, and the reachable set as an OctoMap .bt.
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/manipulability_map.h"

namespace cairn::render {

/// `stem`.png and `stem`.csv. Condition numbers are drawn on a log scale clipped at `clip`
/// (2B/2 truncates at 100); other measures linearly. Singular cells are black. The axes are in
/// the swept joints' units (`unit_i`, `unit_j`: "rad" for revolute, "m" for prismatic joints).
Status WriteJointMapFiles(const geometry::JointGridMap& map, const std::string& stem, double clip, const std::string& unit_i = "rad", const std::string& unit_j = "rad");

/// `path` (.bt): one occupied voxel per reached cell at `resolution`; also `path`.csv with
/// x, y, z, value per sample. When every sample lies in one z plane (a planar arm) it also
/// writes the 2-D grid `path`.grid.csv (cell centre, samples, best value) and `path`.grid.png.
Status WriteReachableSet(const std::vector<geometry::ReachableSample>& samples, double resolution,
                       const std::string& path);

}  // namespace cairn::render
