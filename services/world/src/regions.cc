#include "cairn/services/regions.h"

#include "cairn/geometry/polygon.h"
#include "cairn/services/json_keys.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "cairn/perception/bounded_file.h"
#include "cairn/services/json_codec.h"

namespace cairn::services {
namespace {

constexpr size_t kMaxRegions = 1024;

bool PlainName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; });
}

Status ReadCorner(const nlohmann::json& r, const char* key, const std::string& name, Eigen::Vector3d* out) {
  if (!r.contains(key)) return Status();
  const auto& v = r.at(key);
  if (!v.is_array() || v.size() != 3) return Error{"region \"" + name + "\": " + key + " must be [x, y, z]"};
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) return Error{"region \"" + name + "\": " + key + " must hold numbers"};
    const double x = v[i].get<double>();
    if (!std::isfinite(x)) return Error{"region \"" + name + "\": " + key + " must be finite"};
    (*out)[i] = x;
  }
  return Status();
}

// The centre of the tile whose key coordinates are t << shift (OctoMap keys are centred at 2^15).
double TileCentre(int64_t t, int shift, double resolution) {
  return (static_cast<double>(t << shift) + std::ldexp(1.0, shift - 1) - 32768.0) * resolution;
}

int OwnerOfCentre(const std::vector<Region>& regions, const Eigen::Vector3d& c) {
  for (size_t i = 0; i < regions.size(); ++i)
    if ((c.array() >= regions[i].min.array()).all() && (c.array() < regions[i].max.array()).all())
      return static_cast<int>(i);
  return static_cast<int>(regions.size()) - 1;
}

}  // namespace

Result<RegionTable> RegionTable::FromJson(const std::string& text) {
  nlohmann::json j;
  if (Status parsed = ParseJsonDocument(text, &j); !parsed.ok()) return Error{"a region table: " + parsed.message()};
  if (!j.is_object()) return Error{"a region table must be a JSON object"};
  // Strict, like queries: a box corner spelt "maxx" used to be ignored, making that region the
  // whole map.
  CAIRN_RETURN_IF_ERROR(CheckJsonKeys(j, {"resolution", "tile_depth", "regions"}));
  RegionTable t;
  try {
    if (j.contains("resolution")) t.resolution_ = j.at("resolution").get<double>();
    auto depth = JsonInteger(j, "tile_depth", t.tile_depth_, 1, 16);
    if (!depth) return depth.error();
    t.tile_depth_ = static_cast<int>(*depth);
  } catch (const nlohmann::json::exception&) {
    return Error{"resolution must be a number and tile_depth an integer"};
  }
  if (!(t.resolution_ > 0.001 && t.resolution_ < 100)) return Error{"resolution must be in (0.001, 100) m, got " + geometry::FullPrecision(t.resolution_)};
  if (t.tile_depth_ < 1 || t.tile_depth_ > 16) return Error{"tile_depth must be in 1..16"};
  if (!j.contains("regions") || !j.at("regions").is_array() || j.at("regions").empty())
    return Error{"regions must be a non-empty array"};
  if (j.at("regions").size() > kMaxRegions) return Error{"at most " + std::to_string(kMaxRegions) + " regions"};
  std::set<std::string> names;
  for (const auto& r : j.at("regions")) {
    if (!r.is_object() || !r.contains("name") || !r.at("name").is_string())
      return Error{"every region needs a \"name\""};
    Region region;
    region.name = r.at("name").get<std::string>();
    if (Status keys = CheckJsonKeys(r, {"name", "min", "max"}, "regions[" + std::to_string(t.regions_.size()) + "]");
        !keys.ok())
      return Error{"region \"" + region.name + "\": " + keys.message()};
    if (!PlainName(region.name))
      return Error{"region name \"" + region.name + "\" must be 1-64 letters, digits, '_' or '-'"};
    if (!names.insert(region.name).second) return Error{"region \"" + region.name + "\" is named twice"};
    CAIRN_RETURN_IF_ERROR(ReadCorner(r, "min", region.name, &region.min));
    CAIRN_RETURN_IF_ERROR(ReadCorner(r, "max", region.name, &region.max));
    if (!(region.min.array() < region.max.array()).all())
      return Error{"region \"" + region.name + "\": min must be below max on every axis"};
    t.regions_.push_back(std::move(region));
  }
  return t;
}

Result<RegionTable> RegionTable::Load(const std::string& path) {
  auto text = perception::ReadRegularFile(path, 1 << 20);
  if (!text) return Error{path + ": " + text.message()};
  auto t = FromJson(*text);
  if (!t) return Error{path + ": " + t.message()};
  return t;
}

int RegionTable::IndexOf(const std::string& name) const {
  for (size_t i = 0; i < regions_.size(); ++i)
    if (regions_[i].name == name) return static_cast<int>(i);
  return -1;
}

int RegionTable::OwnerOfTile(uint64_t tile) const {
  const auto [lo, hi] = perception::TileBox(tile, tile_depth_, resolution_);
  return OwnerOfCentre(regions_, 0.5 * (lo + hi));
}

int RegionTable::OwnerOfPoint(const Eigen::Vector3d& p_W) const {
  const auto code = perception::VoxelCodeOf(p_W, resolution_);
  return code ? OwnerOfCode(*code) : -1;
}

std::vector<int> RegionTable::OwnersOf(const perception::VoxelUpdate& update) const {
  std::vector<char> seen(regions_.size(), 0);
  for (const auto* codes : {&update.free, &update.occupied}) {
    uint64_t tile = ~0ULL;
    for (uint64_t c : *codes) {
      const uint64_t t = perception::SubtreeOf(c, tile_depth_);
      if (t == tile) continue;  // codes are sorted: a tile's codes are one run
      tile = t;
      seen[static_cast<size_t>(OwnerOfTile(t))] = 1;
    }
  }
  std::vector<int> out;
  for (size_t i = 0; i < seen.size(); ++i)
    if (seen[i]) out.push_back(static_cast<int>(i));
  return out;
}

std::vector<int> RegionTable::OwnersOfBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                          int64_t max_tiles) const {
  const int shift = 16 - tile_depth_;
  int64_t t0[3], t1[3];
  int64_t count = 1;
  for (int i = 0; i < 3; ++i) {
    // Keys as OctoMap makes them, clamped to the addressable cube.
    const auto key = [&](double x) {
      const double k = std::floor(x / resolution_) + 32768.0;
      return static_cast<int64_t>(std::clamp(std::isnan(k) ? 0.0 : k, 0.0, 65535.0));
    };
    t0[i] = key(std::min(lo[i], hi[i])) >> shift;
    t1[i] = key(std::max(lo[i], hi[i])) >> shift;
    count *= t1[i] - t0[i] + 1;
    if (count > max_tiles) break;
  }
  std::vector<int> out;
  if (count > max_tiles) {
    for (size_t i = 0; i < regions_.size(); ++i) out.push_back(static_cast<int>(i));
    return out;
  }
  std::vector<char> seen(regions_.size(), 0);
  for (int64_t x = t0[0]; x <= t1[0]; ++x)
    for (int64_t y = t0[1]; y <= t1[1]; ++y)
      for (int64_t z = t0[2]; z <= t1[2]; ++z) {
        const Eigen::Vector3d c(TileCentre(x, shift, resolution_), TileCentre(y, shift, resolution_),
                                TileCentre(z, shift, resolution_));
        seen[static_cast<size_t>(OwnerOfCentre(regions_, c))] = 1;
      }
  for (size_t i = 0; i < seen.size(); ++i)
    if (seen[i]) out.push_back(static_cast<int>(i));
  return out;
}

void RegionTable::KeepOwned(int region, perception::VoxelUpdate* update) const {
  for (auto* codes : {&update->free, &update->occupied}) {
    uint64_t tile = ~0ULL;
    bool owned = false;
    codes->erase(std::remove_if(codes->begin(), codes->end(),
                                [&](uint64_t c) {
                                  const uint64_t t = perception::SubtreeOf(c, tile_depth_);
                                  if (t != tile) tile = t, owned = OwnerOfTile(t) == region;
                                  return !owned;
                                }),
                 codes->end());
  }
}

}  // namespace cairn::services
