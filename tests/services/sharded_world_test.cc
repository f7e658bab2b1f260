// A sharded world (docs/scale.md) without DDS: shards built from the bundled sensor log by the
// routing the client does, then every kind of map_query answered by the shards and merged must
// equal the answer of one map built from the whole log.
#include "cairn/services/sharded_map_query.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>

#include "cairn/services/map_queries.h"
#include "cairn/services/map_service.h"
#include "cairn/services/sensor_log.h"

namespace cairn::services {
namespace {

RegionTable Table(const std::string& json) {
  auto t = RegionTable::FromJson(json);
  EXPECT_TRUE(t) << t.message();
  return t ? *t : RegionTable();
}

TEST(RegionTable, RefusesBadTablesWithTheReason) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"[]", "JSON object"},
      {R"({"regions": []})", "non-empty"},
      {R"({"regions": [{"name": "a"}, {"name": "a"}]})", "named twice"},
      {R"({"regions": [{"max": [0, 0, 0]}]})", "needs a \"name\""},
      {R"({"regions": [{"name": "a", "maxx": [0, 0, 0]}]})", "unknown field regions[0].maxx; did you mean max?"},
      {R"({"resolution": 0.1, "region": []})", "unknown field region; did you mean regions?"},
      {R"({"regions": [{"name": "a/b"}]})", "letters, digits"},
      {R"({"regions": [{"name": "a", "min": [1, 0, 0], "max": [0, 5, 5]}]})", "min must be below max"},
      {R"({"regions": [{"name": "a", "max": [0, 0]}]})", "[x, y, z]"},
      {R"({"tile_depth": 0, "regions": [{"name": "a"}]})", "tile_depth"},
      {R"({"tile_depth": 17, "regions": [{"name": "a"}]})", "tile_depth"},
      {R"({"resolution": 0, "regions": [{"name": "a"}]})", "resolution"},
      {R"({"resolution": "x", "regions": [{"name": "a"}]})", "resolution"},
      {std::string(200000, '['), "nests deeper"},  // parsed within the request limits, no recursion
      {R"({"regions": [{"name": "a", "max": [1e999, 0, 0]}]})", "a region table"},
  };
  for (const auto& [json, why] : bad) {
    auto t = RegionTable::FromJson(json);
    ASSERT_FALSE(t) << json;
    EXPECT_NE(t.message().find(why), std::string::npos) << json << " -> " << t.message();
  }
}

// Three regions, the last one the catch-all, boundaries not on tile edges (ownership goes by the
// tile's centre).
constexpr char kThree[] = R"({"resolution": 0.1, "tile_depth": 10, "regions": [
  {"name": "west", "max": [15, 1e9, 1e9]},
  {"name": "north", "min": [-1e9, 2.1, -1e9]},
  {"name": "rest"}]})";

TEST(RegionTable, EveryVoxelHasTheOwnerOfItsTileAndBoxQueriesFindIt) {
  const RegionTable t = Table(kThree);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-30, 30);
  std::set<int> seen;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), 0.2 * u(rng));
    const int owner = t.OwnerOfPoint(p);
    ASSERT_GE(owner, 0);
    seen.insert(owner);
    // The owner is the first region holding the centre of p's tile, else the last.
    const auto code = perception::VoxelCodeOf(p, t.resolution());
    ASSERT_TRUE(code);
    const auto [lo, hi] = perception::TileBox(perception::SubtreeOf(*code, t.tile_depth()), t.tile_depth(), 0.1);
    ASSERT_TRUE((p.array() >= lo.array() - 1e-9).all() && (p.array() <= hi.array() + 1e-9).all()) << p.transpose();
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    const int expected = c.x() < 15 ? 0 : c.y() >= 2.1 ? 1 : 2;
    EXPECT_EQ(owner, expected) << p.transpose();
    // Any box holding p asks p's owner.
    const Eigen::Vector3d d(std::abs(u(rng)) / 10, std::abs(u(rng)) / 10, std::abs(u(rng)) / 10);
    const auto owners = t.OwnersOfBox(p - d, p + d);
    EXPECT_TRUE(std::count(owners.begin(), owners.end(), owner)) << p.transpose();
  }
  EXPECT_EQ(seen.size(), 3u);
  EXPECT_EQ(t.OwnerOfPoint({1e9, 0, 0}), -1);  // outside the addressable cube
  EXPECT_EQ(t.OwnersOfBox({-1e9, -1e9, -1e9}, {1e9, 1e9, 1e9}).size(), 3u);  // too many tiles: everyone
}

using Voxel = std::tuple<double, double, double>;
std::set<Voxel> AsSet(const std::vector<Eigen::Vector3d>& v) {
  std::set<Voxel> s;
  for (const auto& p : v) s.insert({p.x(), p.y(), p.z()});
  return s;
}

struct ShardedWorld {
  std::unique_ptr<MapService> whole;
  std::vector<std::unique_ptr<MapService>> shards;
  std::vector<int> samples_of;  // samples each shard received
};

// The bundled log into one map and, routed as ShardedClient::Route does, into the shards.
ShardedWorld Build(const RegionTable& table) {
  ShardedWorld w;
  MapService::Options whole_options;
  whole_options.resolution = table.resolution();
  w.whole = std::move(*MapService::Open(whole_options));
  for (size_t i = 0; i < table.regions().size(); ++i) {
    MapService::Options o = whole_options;
    o.regions = table;
    o.shard = static_cast<int>(i);
    auto shard = MapService::Open(o);
    EXPECT_TRUE(shard) << shard.message();
    w.shards.push_back(std::move(*shard));
  }
  w.samples_of.assign(table.regions().size(), 0);
  auto log = ReadSensorLog(CAIRN_SOURCE_DIR "/data/world/sensors.cairnlog");
  EXPECT_TRUE(log) << log.message();
  perception::WorldModel routing(table.resolution());
  for (const auto& s : log->samples) {
    EXPECT_TRUE(w.whole->Accept(s)) << "seq " << s.seq;
    std::vector<int> to;
    if (s.kind == SampleKind::kCraters) {
      for (size_t i = 0; i < w.shards.size(); ++i) to.push_back(static_cast<int>(i));
    } else if (auto u = SampleUpdate(s, routing)) {
      to = table.OwnersOf(*u);
    }
    for (int i : to) {
      EXPECT_TRUE(w.shards[static_cast<size_t>(i)]->Accept(s));
      ++w.samples_of[static_cast<size_t>(i)];
    }
  }
  return w;
}

MapQueryReplyMsg Sharded(const ShardedWorld& w, const RegionTable& table, const MapQueryRequestMsg& r) {
  std::vector<std::pair<int, MapQueryReplyMsg>> replies;
  for (int i : ShardsFor(table, r)) {
    QueryContext context;
    context.map = w.shards[static_cast<size_t>(i)].get();
    replies.emplace_back(i, Handle(r, context));
  }
  return MergeShardReplies(table, r, replies);
}

MapQueryReplyMsg Whole(const ShardedWorld& w, const MapQueryRequestMsg& r) {
  QueryContext context;
  context.map = w.whole.get();
  return Handle(r, context);
}

TEST(ShardedWorld, MergedAnswersOfTheShardsEqualOneMapBuiltFromTheWholeLog) {
  const RegionTable table = Table(kThree);
  const ShardedWorld w = Build(table);
  const auto stats = w.whole->Read([](const perception::WorldModel& m) { return m.Stats(); });
  ASSERT_GT(stats.occupied_leaves, 100u);
  for (int n : w.samples_of) EXPECT_GT(n, 0);  // the split cuts through the data: every shard holds some
  const Eigen::Vector3d lo = stats.min - Eigen::Vector3d::Constant(0.5), hi = stats.max + Eigen::Vector3d::Constant(0.5);

  // The whole scene holds more voxels than one reply lists (the crater columns): both say so.
  MapQueryRequestMsg box;
  box.kind = "box";
  box.min = lo, box.max = hi;
  const auto whole_all = Whole(w, box), merged_all = Sharded(w, table, box);
  EXPECT_EQ(whole_all.voxels.size(), kMaxBoxVoxels);
  EXPECT_EQ(merged_all.voxels.size(), kMaxBoxVoxels);
  EXPECT_NE(whole_all.message.find("truncated"), std::string::npos) << whole_all.message;
  EXPECT_NE(merged_all.message.find("truncated"), std::string::npos) << merged_all.message;
  // Above ground (no crater columns) the box fits one reply: the same voxels, each once.
  box.min.z() = 0;
  const auto whole_box = Whole(w, box), merged_box = Sharded(w, table, box);
  ASSERT_EQ(merged_box.status, QueryStatus::kOk) << merged_box.message;
  EXPECT_GT(whole_box.voxels.size(), 1000u);
  EXPECT_LT(whole_box.voxels.size(), kMaxBoxVoxels);
  EXPECT_EQ(merged_box.voxels.size(), whole_box.voxels.size());  // no voxel twice
  EXPECT_EQ(AsSet(merged_box.voxels), AsSet(whole_box.voxels));
  // Each shard keeps only its own tiles, and answers for them only (its part of the crater
  // columns included).
  MapQueryRequestMsg craters = box;
  craters.min.z() = -0.2, craters.max.z() = 0;
  for (size_t i = 0; i < w.shards.size(); ++i) {
    for (const auto& leaf : w.shards[i]->Read([](const perception::WorldModel& m) { return m.Leaves(); })) {
      ASSERT_GE(leaf.depth, table.tile_depth());
      ASSERT_EQ(table.OwnerOfCode(leaf.code), static_cast<int>(i)) << "shard " << i;
    }
    QueryContext context;
    context.map = w.shards[i].get();
    const auto answer = Handle(craters, context);
    EXPECT_GT(answer.voxels.size(), 0u) << "shard " << i;
    for (const auto& p : answer.voxels) ASSERT_EQ(table.OwnerOfPoint(p), static_cast<int>(i)) << p.transpose();
  }

  // Statistics add up to the whole map's: each crater column voxel is counted by its owner only
  // (every shard used to keep every column: 808,802 occupied leaves merged against 425,372).
  MapQueryRequestMsg stats_query;
  stats_query.kind = "stats";
  const auto whole_stats = Whole(w, stats_query).stats, merged_stats = Sharded(w, table, stats_query).stats;
  ASSERT_GT(whole_stats.occupied_leaves, 0u);
  EXPECT_NEAR(static_cast<double>(merged_stats.occupied_leaves), static_cast<double>(whole_stats.occupied_leaves),
              0.01 * static_cast<double>(whole_stats.occupied_leaves));
  EXPECT_EQ(merged_stats.craters, whole_stats.craters);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(merged_stats.min[k], whole_stats.min[k], 1e-6) << k;
    EXPECT_NEAR(merged_stats.max[k], whole_stats.max[k], 1e-6) << k;
  }

  for (double z : {-0.25, 0.05, 0.25, 0.55, 1.05}) {  // -0.25: through the crater columns
    MapQueryRequestMsg slice;
    slice.kind = "slice";
    slice.min = lo, slice.max = hi, slice.z = z;
    const auto a = Whole(w, slice), b = Sharded(w, table, slice);
    ASSERT_EQ(b.status, QueryStatus::kOk) << b.message;
    EXPECT_EQ(a.grid.data, b.grid.data) << "z " << z;
  }

  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y()), uz(lo.z(), hi.z()), ua(-3.2, 3.2);
  int hits = 0;
  for (int k = 0; k < 300; ++k) {
    MapQueryRequestMsg ray;
    ray.kind = "raycast";
    ray.point = {ux(rng), uy(rng), 0.3};
    ray.direction = {std::cos(ua(rng)), std::sin(ua(rng)), 0.1 * ua(rng)};
    ray.max_range = 15;
    const auto a = Whole(w, ray), b = Sharded(w, table, ray);
    ASSERT_EQ(a.hit, b.hit) << "ray " << k;
    if (a.hit) {
      EXPECT_EQ(a.hit_point, b.hit_point) << "ray " << k;
    }
    hits += a.hit;

    MapQueryRequestMsg at;
    at.kind = "occupancy";
    at.point = {ux(rng), uy(rng), uz(rng)};
    const auto c = Whole(w, at), d = Sharded(w, table, at);
    EXPECT_EQ(c.occupancy, d.occupancy) << at.point.transpose();
    EXPECT_EQ(c.probability, d.probability) << at.point.transpose();
  }
  EXPECT_GT(hits, 30);  // the rays meet the map, not only empty space
}

TEST(ShardedWorld, AShardThatFailsNamesItselfInTheMergedAnswer) {
  const RegionTable table = Table(kThree);
  MapQueryRequestMsg r;
  r.id = "q";
  r.kind = "box";
  MapQueryReplyMsg ok, bad;
  ok.status = QueryStatus::kOk;
  bad.status = QueryStatus::kTimeout;
  bad.message = "deadline passed";
  const auto merged = MergeShardReplies(table, r, {{0, ok}, {1, bad}});
  EXPECT_EQ(merged.status, QueryStatus::kTimeout);
  EXPECT_EQ(merged.id, "q");
  EXPECT_EQ(merged.message, "shard north: deadline passed");
}

// A shard's slice is checked against its own dimensions before a cell of it is used: one whose
// cells do not fill width x height (a cut-down reply, as the wire's old 100,000 bound made) is an
// error naming the shard; it used to be written past the end of the vector (SIGSEGV, or glibc's
// "malloc(): invalid next size").
TEST(ShardedWorld, ASliceThatDoesNotFillItsGridIsAnErrorNotACrash) {
  const RegionTable table = Table(kThree);
  MapQueryRequestMsg r;
  r.id = "s";
  r.kind = "slice";
  r.max = {30, 38, 0};
  MapQueryReplyMsg full, cut;
  full.status = cut.status = QueryStatus::kOk;
  full.grid.resolution = cut.grid.resolution = 0.1;
  full.grid.width = cut.grid.width = 300;
  full.grid.height = cut.grid.height = 380;
  full.grid.data.assign(300 * 380, 0);
  cut.grid.data.assign(100000, 0);
  for (const auto& replies : {std::vector<std::pair<int, MapQueryReplyMsg>>{{0, cut}, {1, full}},
                              std::vector<std::pair<int, MapQueryReplyMsg>>{{0, full}, {1, cut}}}) {
    const auto merged = MergeShardReplies(table, r, replies);
    EXPECT_EQ(merged.status, QueryStatus::kInternalError);
    EXPECT_EQ(merged.id, "s");
    EXPECT_NE(merged.message.find("sent a 300 x 380 grid with 100000 cells"), std::string::npos) << merged.message;
  }
  MapQueryReplyMsg shifted = full;
  shifted.grid.x0 = 5;
  const auto misaligned = MergeShardReplies(table, r, {{0, full}, {1, shifted}});
  EXPECT_EQ(misaligned.status, QueryStatus::kInternalError);
  EXPECT_NE(misaligned.message.find("does not line up"), std::string::npos) << misaligned.message;
  const auto fine = MergeShardReplies(table, r, {{0, full}, {1, full}});
  EXPECT_EQ(fine.status, QueryStatus::kOk) << fine.message;
  EXPECT_EQ(fine.grid.data.size(), 300u * 380u);
}

TEST(ShardedWorld, AShardNeedsATableOfItsOwnResolution) {
  MapService::Options o;
  o.resolution = 0.2;
  o.regions = Table(kThree);
  o.shard = 0;
  auto opened = MapService::Open(o);
  ASSERT_FALSE(opened);
  EXPECT_NE(opened.message().find("resolution"), std::string::npos) << opened.message();
  o.resolution = 0.1;
  o.shard = 3;
  EXPECT_FALSE(MapService::Open(o));
}

}  // namespace
}  // namespace cairn::services
