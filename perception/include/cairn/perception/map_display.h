#pragma once
// What octomap_server shows of a map besides the tree itself (docs/ros.md): the projected 2-D map
// (its projected_map) and the occupied leaves grouped by depth (its occupied_cells_vis_array, one
// cube list per depth), both over the leaves that overlap a height band (its occupancy_min_z /
// occupancy_max_z), from the tree with the crater columns composed in.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "cairn/perception/world_model.h"

namespace cairn::perception {

struct MapDisplay {
  /// The map's known xy extent in cells of the resolution: 100 where an occupied leaf overlapping
  /// the band covers the cell, else 0 where a free one does, else -1 (octomap_server's
  /// update2DMap, at full depth).
  OccupancyGrid projected;
  /// Centres of the occupied leaves overlapping the band, by the leaf's depth (0..16).
  std::array<std::vector<Eigen::Vector3d>, 17> occupied_by_depth;
  /// The z extent of all the map's leaves (octomap_server colours cubes by height over it).
  double min_z = 0, max_z = 0;
};

/// One pass over the leaves; a leaf overlaps the band when its extent meets [min_z, max_z].
/// `filter_speckles` (octomap_server's filter_speckles): a voxel-size occupied leaf none of whose
/// 26 neighbours is occupied is left out of both (the tree itself keeps it). octomap_server's own
/// check compares the leaf's depth with the tree depth + 1, which no leaf has, so there the
/// parameter filters nothing; this is what it describes.
MapDisplay DisplayOf(const WorldModel& map, double min_z, double max_z, bool filter_speckles = false);

}  // namespace cairn::perception
