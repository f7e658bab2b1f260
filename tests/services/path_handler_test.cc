#include "cairn/services/path_queries.h"

#include "cairn/services/handlers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cairn/services/detail/query_idl.h"
#include "cairn/services/json_codec.h"

namespace cairn::services {
namespace {

using geometry::Ring;

const Ring kSquare = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};

PathRequestMsg Request(std::string id) {
  PathRequestMsg r;
  r.id = std::move(id);
  r.query = {{-5, 5}, {15, 5}, 1.0, 0.02};
  return r;
}

// A request answered as cairnd and `cairn query` answer it: validated once, then handled.
PathReplyMsg Answered(const PathRequestMsg& r, const World& world) {
  QueryContext context;
  context.world = &world;
  return Answer<PathQuery>(r, context);
}

TEST(PathHandlerTest, EchoesIdAndUsesWorldCraters) {
  World world;
  ASSERT_TRUE(world.SetCraters({kSquare}, 1).ok());
  const PathReplyMsg reply = HandlePath(Request("q1"), world);
  EXPECT_EQ(reply.id, "q1");
  EXPECT_EQ(reply.status, QueryStatus::kOk);
  EXPECT_GT(reply.length, 20.0);
}

TEST(PathHandlerTest, RequestCratersOverrideTheWorld) {
  World world;
  ASSERT_TRUE(world.SetCraters({kSquare}, 1).ok());
  PathRequestMsg r = Request("q2");
  r.craters = std::vector<Ring>{};
  EXPECT_DOUBLE_EQ(HandlePath(r, world).length, 20.0);
}

// PrepareRecent builds the new set's graph for the growth options used before, so a query with
// a deadline already past is still answered from it; without it that query says TIMEOUT.
TEST(PathHandlerTest, PrepareRecentBuildsTheNewSetForRadiiUsedBefore) {
  World world;
  ASSERT_TRUE(world.SetCraters({kSquare}, 1).ok());
  ASSERT_EQ(HandlePath(Request("used"), world).status, QueryStatus::kOk);  // radius 1.0 now "recent"
  const Ring moved = {{2, 2}, {12, 2}, {12, 12}, {2, 12}};
  ASSERT_TRUE(world.SetCraters({moved}, 2).ok());
  const auto past = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  EXPECT_EQ(HandlePath(Request("late"), world, nullptr, past).status, QueryStatus::kTimeout);
  world.PrepareRecent(nullptr);
  const PathReplyMsg prepared = HandlePath(Request("prepared"), world, nullptr, past);
  ASSERT_EQ(prepared.status, QueryStatus::kOk) << prepared.message;
  World fresh;
  ASSERT_TRUE(fresh.SetCraters({moved}, 2).ok());
  EXPECT_EQ(prepared.length, HandlePath(Request("fresh"), fresh).length);
  std::atomic<bool> cancel{true};
  ASSERT_TRUE(world.SetCraters({kSquare}, 3).ok());
  world.PrepareRecent(&cancel);  // cancelled: nothing built, nothing cached
  EXPECT_EQ(HandlePath(Request("still-late"), world, nullptr, past).status, QueryStatus::kTimeout);
}

TEST(PathHandlerTest, RejectedCraterSetLeavesTheWorldUnchanged) {
  World world;
  ASSERT_TRUE(world.SetCraters({kSquare}, 1).ok());
  const double before = HandlePath(Request("a"), world).length;
  auto error = world.SetCraters({kSquare, Ring{{0, 0}, {2, 2}, {2, 0}, {0, 2}}}, 2);
  ASSERT_FALSE(error.ok());
  EXPECT_EQ(world.version(), 1u);
  EXPECT_EQ(HandlePath(Request("b"), world).length, before);
}

TEST(PathHandlerTest, HostileInputsAreInvalidRequests) {
  World world;
  PathRequestMsg r = Request("h");
  r.query.goal.x = std::numeric_limits<double>::quiet_NaN();
  PathReplyMsg reply = Answered(r, world);
  EXPECT_EQ(reply.status, QueryStatus::kInvalidRequest);
  EXPECT_EQ(reply.id, "h");
  EXPECT_NE(reply.message.find("goal is not finite"), std::string::npos) << reply.message;

  r = Request("big");
  Ring huge;
  for (int i = 0; i < 1000000; ++i) {
    const double a = 2 * M_PI * i / 1000000;
    huge.push_back({100 + 5 * std::cos(a), 5 * std::sin(a)});
  }
  r.craters = std::vector<Ring>{huge};
  reply = Answered(r, world);
  EXPECT_EQ(reply.status, QueryStatus::kInvalidRequest);
  // Refused by the field's declared maximum (ElementMaxSize), as over DDS and in JSON.
  EXPECT_NE(reply.message.find("craters[0] has 1000000 entries, more than its maximum of 200000"), std::string::npos)
      << reply.message;

  r = Request("empty");
  r.craters = std::vector<Ring>{Ring{}};
  reply = Answered(r, world);
  EXPECT_EQ(reply.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(reply.message.find("crater 0 has 0 vertices"), std::string::npos) << reply.message;

  r = Request("inf-radius");
  r.query.robot_radius = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Answered(r, world).status, QueryStatus::kInvalidRequest);
}

// Map footprints join the craters; without a map the request is refused, not planned blind.
TEST(PathHandlerTest, UseMapPlansAroundMapFootprintsOrRefuses) {
  World world;
  PathRequestMsg r = Request("m1");
  r.use_map = true;
  PathReplyMsg reply = HandlePath(r, world);
  EXPECT_EQ(reply.status, QueryStatus::kInvalidRequest);
  EXPECT_EQ(reply.id, "m1");
  EXPECT_NE(reply.message.find("no world map"), std::string::npos) << reply.message;
  reply = HandlePath(r, world, MapFileFootprints(""));
  EXPECT_EQ(reply.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(reply.message.find("\"map\""), std::string::npos) << reply.message;
  reply = HandlePath(r, world, MapFileFootprints("/nonexistent/map.bt"));
  EXPECT_EQ(reply.status, QueryStatus::kInvalidRequest);
  // A source with the square as the map's one obstacle: the same answer as the square as a crater.
  const MapFootprintSource square = [](const perception::FootprintOptions&, std::vector<Ring>* out) {
    *out = {kSquare};
    return Status();
  };
  reply = HandlePath(r, world, square);
  ASSERT_EQ(reply.status, QueryStatus::kOk) << reply.message;
  World with_crater;
  ASSERT_TRUE(with_crater.SetCraters({kSquare}, 1).ok());
  const PathReplyMsg expected = HandlePath(Request("m1"), with_crater);
  EXPECT_DOUBLE_EQ(reply.length, expected.length);
  EXPECT_EQ(reply.path, expected.path);
}

// Planner benchmarks, item 3: `planner` picks OMPL on the same grown obstacles; the reply names
// the planner and its time; the JSON and IDL forms carry the new fields; bad names and limits are
// INVALID_REQUEST naming the choices.
TEST(PathHandlerTest, AnOmplPlannerAnswersOnTheSameObstacles) {
  World world;
  ASSERT_TRUE(world.SetCraters({kSquare}, 1).ok());
  const PathReplyMsg exact = HandlePath(Request("exact"), world);
  ASSERT_EQ(exact.status, QueryStatus::kOk);
  EXPECT_EQ(exact.planner, "visibility_graph");
  EXPECT_EQ(exact.planning_time, 0.0);
  PathRequestMsg r = Request("rrt");
  r.planner = "RRTConnect";
  r.time_limit = 2.0;
  r.seed = 9;
  r.simplify = true;
  const PathReplyMsg a = HandlePath(r, world), b = HandlePath(r, world);
  ASSERT_EQ(a.status, QueryStatus::kOk) << a.message;
  EXPECT_EQ(a.planner, "RRTConnect");
  EXPECT_GT(a.planning_time, 0.0);
  EXPECT_GE(a.length, exact.length - 1e-9);
  EXPECT_EQ(a.path, b.path) << "seeded";
  // The request's own craters: OMPL on their grown obstacles (no visibility graph is built).
  PathRequestMsg own = r;
  own.craters = std::vector<Ring>{kSquare};
  const PathReplyMsg c = HandlePath(own, World());
  ASSERT_EQ(c.status, QueryStatus::kOk) << c.message;
  EXPECT_GE(c.length, exact.length - 1e-9);
  // Through JSON and IDL unchanged.
  PathRequestMsg parsed;
  {
    const auto st = ParsePathRequest(PathRequestToJson(r), &parsed);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  EXPECT_EQ(parsed.planner, "RRTConnect");
  EXPECT_EQ(parsed.time_limit, 2.0);
  EXPECT_EQ(parsed.seed, 9u);
  EXPECT_TRUE(parsed.simplify);
  PathReplyMsg back;
  {
    const auto st = ParsePathReply(PathReplyToJson(a), &back);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  EXPECT_EQ(back.planner, "RRTConnect");
  EXPECT_EQ(back.planning_time, a.planning_time);
  // Refusals.
  r.planner = "Dijkstra";
  PathReplyMsg bad = Answered(r, world);  // refusals are the validation's, before the handler
  EXPECT_EQ(bad.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(bad.message.find("known: visibility_graph, ABITstar"), std::string::npos) << bad.message;
  r.planner = "PRMstar";
  r.time_limit = -1;
  EXPECT_EQ(Answered(r, world).status, QueryStatus::kInvalidRequest);
  for (const char* text : {R"({"type":"path","start":[0,0],"goal":[1,1],"robot_radius":1,"seed":0})",
                           R"({"type":"path","start":[0,0],"goal":[1,1],"robot_radius":1,"seed":1.5})",
                           R"({"type":"path","start":[0,0],"goal":[1,1],"robot_radius":1,"planner":7})",
                           R"({"type":"path","start":[0,0],"goal":[1,1],"robot_radius":1,"simplify":"yes"})"}) {
    PathRequestMsg m;
    EXPECT_FALSE(ParsePathRequest(text, &m).ok()) << text;
  }
}

// Planner benchmarks, item 3: "state_space": "dubins" / "reeds_shepp" with a turning radius — a
// curved path (dense polyline of the curve, its own length) that keeps the robot radius from the
// crater, never shorter than the R² optimum; the fields survive JSON and IDL; the visibility graph
// and a missing radius are refused by name.
TEST(PathHandlerTest, CurvedStateSpacesGiveDrivablePathsAndAreRefusedWithoutAnOmplPlanner) {
  World world;
  ASSERT_TRUE(world.SetCraters({kSquare}, 1).ok());
  const PathReplyMsg exact = Answered(Request("exact"), world);
  ASSERT_EQ(exact.status, QueryStatus::kOk);
  PathRequestMsg r = Request("dubins");
  r.planner = "RRTstar";
  r.time_limit = 1.0;
  r.seed = 4;
  r.state_space = "dubins";
  r.turning_radius = 2.0;
  r.start_yaw = M_PI / 4, r.goal_yaw = M_PI / 4;
  const PathReplyMsg a = Answered(r, world);
  ASSERT_EQ(a.status, QueryStatus::kOk) << a.message;
  EXPECT_GE(a.length, exact.length - 1e-9);
  ASSERT_GT(a.path.size(), 10u);
  double clearance = 1e300;
  for (size_t i = 1; i < a.path.size(); ++i)
    clearance = std::min(clearance, geometry::SegmentDistanceToPolygon(kSquare, a.path[i - 1], a.path[i]));
  EXPECT_GE(clearance, r.query.robot_radius - 1e-6);
  PathRequestMsg parsed;
  {
    const auto st = ParsePathRequest(PathRequestToJson(r), &parsed);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  EXPECT_EQ(parsed.state_space, "dubins");
  EXPECT_EQ(parsed.turning_radius, 2.0);
  EXPECT_EQ(parsed.goal_yaw, M_PI / 4);
  const PathRequestMsg round = detail::FromIdl(detail::ToIdl(r));
  EXPECT_EQ(round.state_space, "dubins");
  EXPECT_EQ(round.turning_radius, 2.0);
  EXPECT_EQ(round.start_yaw, M_PI / 4);
  PathRequestMsg vg = r;
  vg.planner = "visibility_graph";
  const PathReplyMsg refused = Answered(vg, world);
  EXPECT_EQ(refused.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(refused.message.find("needs an OMPL planner"), std::string::npos) << refused.message;
  PathRequestMsg no_radius = r;
  no_radius.turning_radius = 0;
  EXPECT_NE(Answered(no_radius, world).message.find("turning_radius"), std::string::npos);
  PathRequestMsg unknown = r;
  unknown.state_space = "hovercraft";
  EXPECT_NE(Answered(unknown, world).message.find("reeds_shepp"), std::string::npos);
}

}  // namespace
}  // namespace cairn::services

namespace cairn::services {
namespace {

// Roadmap planners keep undirected edges, but a Dubins motion from b to a is not the one from a
// to b reversed: every edge must be clear both ways. On the runway's end-to-end Dubins problem
// (where bench-planners' independent check caught PRM* cutting a crater) every PRM* and
// LazyPRM* path keeps the robot radius from every crater, checked against the craters themselves.
TEST(PathHandlerTest, RoadmapPlannersGiveClearDubinsPaths) {
  auto craters = ReadCraterFile(std::string(CAIRN_SOURCE_DIR) + "/data/runway/craters.json");
  ASSERT_TRUE(craters) << craters.message();
  World world;
  ASSERT_TRUE(world.SetCraters(*craters, 1).ok());
  int solved = 0;
  for (const std::string planner : {"PRMstar", "LazyPRMstar"})
    for (unsigned seed = 1; seed <= 4; ++seed) {
      PathRequestMsg r;
      r.id = planner + std::to_string(seed);
      r.query = {{-5, 18}, {145, 18}, 2.45, 0.02};
      r.planner = planner;
      r.seed = seed;
      r.time_limit = 0.5;
      r.state_space = "dubins";
      r.turning_radius = 2.78;
      const PathReplyMsg reply = HandlePath(r, world);
      if (reply.status != QueryStatus::kOk) continue;
      ++solved;
      double clearance = INFINITY;
      for (size_t i = 1; i < reply.path.size(); ++i)
        for (const auto& c : *craters)
          clearance = std::min(clearance, geometry::SegmentDistanceToPolygon(c, reply.path[i - 1], reply.path[i]));
      EXPECT_GE(clearance, 2.45 - 1e-6) << r.id;
    }
  EXPECT_GE(solved, 4);
}

}  // namespace
}  // namespace cairn::services
