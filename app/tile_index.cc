#include "tile_index.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cairn/services/json_keys.h"
#include "cairn/services/sensor_samples.h"

namespace cairn::app {

Result<TileIndex> ParseTileIndex(const std::string& text) {
  const nlohmann::json index = nlohmann::json::parse(text, nullptr, false);
  // Each type checked before a value is taken: `"format": 5` made json::value throw (the fuzzer's
  // regression-tile-index-format-number).
  const auto format = index.is_object() ? index.find("format") : index.end();
  if (index.is_discarded() || !index.is_object() || format == index.end() || !format->is_string() ||
      *format != "cairn-tiles-1")
    return Error{"not a Cairn tile index (a JSON object with \"format\": \"cairn-tiles-1\")"};
  CAIRN_RETURN_IF_ERROR(services::CheckJsonKeys(
      index, {"format", "resolution", "tile_depth", "tile_edge_m", "ranks", "craters", "crater_depth", "tiles"}));
  TileIndex out;
  try {
    out.resolution = index.at("resolution").get<double>();
    // The map's own range (MapService): 0 or -1 used to exit 0 with a .bt Cairn's readers refuse.
    if (!(out.resolution > 0.001 && out.resolution < 100))
      return Error{"resolution must be in (0.001, 100) m, got " + geometry::FullPrecision(out.resolution)};
    const auto& tiles = index.at("tiles");
    if (!tiles.is_array() || tiles.size() > kMaxIndexTiles)
      return Error{"tiles must be an array of at most " + std::to_string(kMaxIndexTiles) + " entries"};
    for (const auto& e : tiles) {
      CAIRN_RETURN_IF_ERROR(services::CheckJsonKeys(
          e, {"tile", "file", "owner", "min", "max", "nodes", "leaves", "occupied_leaves"}, "tiles[]"));
      const std::string file = e.at("file").get<std::string>();
      // A tile is a file under the index's directory ("tiles/<code>.ot"), never a path out of it.
      const std::filesystem::path path(file);
      bool escapes = file.empty() || path.is_absolute();
      for (const auto& part : path) escapes = escapes || part == "..";
      if (escapes) return Error{"tile file \"" + file + "\" must be a relative path under the index's directory"};
      out.files.push_back(file);
    }
    const auto craters = index.value("craters", nlohmann::json::array());
    if (!craters.is_array()) return Error{"craters must be an array of polygons"};
    for (const auto& r : craters) {
      if (!r.is_array()) return Error{"each crater must be an array of [x, y] vertices"};
      geometry::Ring ring;
      for (const auto& v : r) ring.push_back({v.at(0).get<double>(), v.at(1).get<double>()});
      out.craters.push_back(std::move(ring));
    }
    out.crater_depth = index.value("crater_depth", 0.5);
  } catch (const nlohmann::json::exception& e) {
    return Error{e.what()};
  }
  if (!out.craters.empty()) {
    // The same budget as cairnd's crater samples (4e7 voxels of rasterising): one +-3000 m crater
    // used to take 5 GB in map-merge.
    services::SensorSample layer;
    layer.kind = services::SampleKind::kCraters;
    layer.craters.craters = out.craters;
    layer.craters.depth = out.crater_depth;
    CAIRN_RETURN_IF_ERROR(services::ValidateSample(layer, out.resolution));
  }
  return out;
}

}  // namespace cairn::app
