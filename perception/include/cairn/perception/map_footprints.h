#pragma once
// The live map as 2-D obstacles for the path planner (issue 3: "path queries may use the live
// map's obstacles as well as the craters"). Occupied sensor voxels within a height band — above
// the ground the echoes of a sonar ring paint, below what the vehicle can pass under — are
// projected onto the ground plane's cells and cut into square tiles (1 m by default); within each
// tile, every 8-connected group of cells becomes the convex hull of its cells' corners. A hull
// over-approximates a concave group — conservative — but only within its tile: hulls of whole
// components did not work, since a sonar ring's echo arcs join into bands along both sides of the
// vehicle's track whose hull covered the track itself. Tiles' hulls overlap at most along shared
// cell edges, which the planner's union handles. Crater columns are not included: the planner has the
// crater polygons themselves.
#include <optional>
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/polygon.h"
#include "cairn/perception/world_model.h"

namespace cairn::perception {

struct FootprintOptions {
  double z_min = 0.15;  // [m] voxels entirely below this are ground (or crater floor)
  double z_max = 2.0;   // [m] voxels entirely above this are overhead
  double tile = 1.0;    // [m] side of the tiles a component is cut into (>= the map resolution)
  int max_footprints = 10000;
};

Status ValidateFootprintOptions(const FootprintOptions& options);

/// Footprint polygons (counter-clockwise) of the map's obstacles in the band; an error when the
/// options are bad or there are more than `max_footprints` components.
Status MapFootprints(const WorldModel& map, const FootprintOptions& options,
                     std::vector<geometry::Ring>* footprints);

}  // namespace cairn::perception
