#include "cairn/services/path_handler.h"

#include <gtest/gtest.h>

#include <limits>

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

TEST(PathHandlerTest, EchoesIdAndUsesWorldCraters) {
  World world;
  ASSERT_EQ(world.SetCraters({kSquare}, 1), std::nullopt);
  const PathReplyMsg reply = HandlePath(Request("q1"), world);
  EXPECT_EQ(reply.id, "q1");
  EXPECT_EQ(reply.status, planning::PathStatus::kOk);
  EXPECT_GT(reply.length, 20.0);
}

TEST(PathHandlerTest, RequestCratersOverrideTheWorld) {
  World world;
  ASSERT_EQ(world.SetCraters({kSquare}, 1), std::nullopt);
  PathRequestMsg r = Request("q2");
  r.craters = std::vector<Ring>{};
  EXPECT_DOUBLE_EQ(HandlePath(r, world).length, 20.0);
}

TEST(PathHandlerTest, RejectedCraterSetLeavesTheWorldUnchanged) {
  World world;
  ASSERT_EQ(world.SetCraters({kSquare}, 1), std::nullopt);
  const double before = HandlePath(Request("a"), world).length;
  auto error = world.SetCraters({kSquare, Ring{{0, 0}, {2, 2}, {2, 0}, {0, 2}}}, 2);
  ASSERT_TRUE(error);
  EXPECT_EQ(world.version(), 1u);
  EXPECT_EQ(HandlePath(Request("b"), world).length, before);
}

TEST(PathHandlerTest, HostileInputsAreInvalidRequests) {
  World world;
  PathRequestMsg r = Request("h");
  r.query.goal.x = std::numeric_limits<double>::quiet_NaN();
  PathReplyMsg reply = HandlePath(r, world);
  EXPECT_EQ(reply.status, planning::PathStatus::kInvalidRequest);
  EXPECT_EQ(reply.id, "h");
  EXPECT_NE(reply.message.find("goal is not finite"), std::string::npos) << reply.message;

  r = Request("big");
  Ring huge;
  for (int i = 0; i < 1000000; ++i) {
    const double a = 2 * M_PI * i / 1000000;
    huge.push_back({100 + 5 * std::cos(a), 5 * std::sin(a)});
  }
  r.craters = std::vector<Ring>{huge};
  reply = HandlePath(r, world);
  EXPECT_EQ(reply.status, planning::PathStatus::kInvalidRequest);
  EXPECT_NE(reply.message.find("too many crater vertices: 1000000"), std::string::npos);

  r = Request("empty");
  r.craters = std::vector<Ring>{Ring{}};
  reply = HandlePath(r, world);
  EXPECT_EQ(reply.status, planning::PathStatus::kInvalidRequest);
  EXPECT_NE(reply.message.find("crater 0 has 0 vertices"), std::string::npos) << reply.message;

  r = Request("inf-radius");
  r.query.robot_radius = std::numeric_limits<double>::infinity();
  EXPECT_EQ(HandlePath(r, world).status, planning::PathStatus::kInvalidRequest);
}

}  // namespace
}  // namespace cairn::services
