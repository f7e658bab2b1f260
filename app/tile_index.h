#pragma once
// The tiles index of `cairn build-map --mpi --tiles DIR` (DIR/index.json, "cairn-tiles-1"), read
// strictly for `cairn map-merge`: unknown keys are errors, the resolution has the map's range,
// the crater layer has cairnd's work budget, and the counts are bounded before use. Apart from
// the merge so that its fuzz harness (tests/fuzz) links only this.
#include <string>
#include <vector>

#include "cairn/common/result.h"
#include "cairn/geometry/polygon.h"

namespace cairn::app {

struct TileIndex {
  double resolution = 0.1;
  std::vector<std::string> files;  // each tile's map file, relative to the index's directory
  std::vector<geometry::Ring> craters;
  double crater_depth = 0.5;
};

/// Most tiles one index may list (a 16-bit octree at tile depth 16 has 2^16 per axis pair; far
/// more than a site needs).
inline constexpr size_t kMaxIndexTiles = 1u << 20;

/// The index in `text`, or why it cannot be merged.
Result<TileIndex> ParseTileIndex(const std::string& text);

}  // namespace cairn::app
