#pragma once
// Pictures of a crater field, its grown obstacles, the visibility graph, planned paths and a
// driven trace, as SVG and PNG (cairo).
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/polygon.h"
#include "cairn/perception/ultrasonic_ring.h"

namespace cairn::render {

struct Scene {
  std::vector<geometry::Ring> craters;
  std::vector<geometry::PolygonWithHoles> grown;
  std::vector<std::pair<geometry::Vec2, geometry::Vec2>> visibility_edges;
  std::vector<std::vector<geometry::Vec2>> paths;  // first drawn boldest
  std::vector<geometry::Vec2> trace;
  std::vector<perception::Disc> obstacles;
  std::string title;
  double grown_by = 0;             // [m] the growth of `grown` (the legend says it)
  std::vector<std::string> notes;  // extra lines under the legend (e.g. "obstacles at t = 71.5 s")
  /// Paths with their own legend entry and colour (e.g. each planner's best path), drawn over
  /// `paths`; the first one's ends are the start and goal when `paths` is empty.
  std::vector<std::pair<std::string, std::vector<geometry::Vec2>>> labelled_paths;
};

/// Writes `stem`.svg and `stem`.png; an Error names what could not be written.
Status RenderScene(const Scene& scene, const std::string& stem);

}  // namespace cairn::render
