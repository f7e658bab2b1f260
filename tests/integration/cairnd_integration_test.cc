// Integration tests against a real cairnd over real Fast DDS on loopback. Each test starts its
// own server on a domain derived from the test process id and stops it itself.
#include <gtest/gtest.h>

#include <dirent.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/files.h"
#include "cairn/perception/point_cloud_io.h"
#include "cairn/planning/moving_obstacles.h"
#include "cairn/render/image_io.h"
#include "cairn/services/arm_messages.h"
#include "cairn/services/arm_queries.h"
#include "cairn/services/dds_client.h"
#include "cairn/services/ginv_messages.h"
#include "cairn/services/ginv_queries.h"
#include "cairn/services/handlers.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/map_queries.h"
#include "cairn/services/map_service.h"
#include "cairn/services/path_queries.h"
#include "cairn/services/stewart_messages.h"
#include "cairn/services/stewart_queries.h"
#include "cairn/services/tracker.h"
#include "cairn/services/tracking_messages.h"
#include "cairn/services/tracking_queries.h"
#include "cairn/sim/runway.h"
#include "cairn/testing/cairnd_process.h"
#include "cairn/testing/server.h"
#include "common/random_field.h"
#include "common/sanitizers.h"
#include "common/status_testing.h"
#include "runway_files.h"

namespace cairn::services {
using namespace cairn::sim;  // NOLINT: kFoot
using cairn::app::LoadRunway;
using namespace cairn::render;  // NOLINT: LoadGrayPng

namespace {

using namespace std::chrono_literals;
using geometry::Ring;

// A domain no other test process is using (tests run side by side under ctest -j).
int TestDomain() {
  static const int domain = cairn::testing::FreeDomain();
  return domain;
}

DdsConfig Config() {
  DdsConfig c;
  c.domain_id = TestDomain();
  return c;
}

class CairndTest : public ::testing::Test {
 protected:
  void StartServer(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--domain", std::to_string(TestDomain())};
    args.insert(args.end(), extra.begin(), extra.end());
    ASSERT_TRUE(server_.Start(args, 15s)) << server_.output();
  }
  std::unique_ptr<DdsClient> Client() {
    auto client = DdsClient::Create(Config());
    EXPECT_TRUE(client) << client.message();
    if (!client) return nullptr;
    return std::move(*client);
  }
  // Writes the test bags (write_ros1_bags.py) beside a fresh data directory `name`, plays `bag`
  // into a fresh cairnd on it and expects the served map to be `cairn build-map`'s of the same
  // bag, byte for byte; *report gets play's report.
  void ExpectPlayedBagGivesBuildMapsMap(const std::string& name, const std::string& bag, nlohmann::json* report);
  void TearDown() override {
    if (server_.pid() > 0) {
      EXPECT_EQ(server_.Stop(SIGTERM, 10s), 0) << server_.output();
    }
  }
  testing::CairndProcess server_;
};

PathRequestMsg Request(const std::string& id, geometry::Vec2 start, geometry::Vec2 goal,
                       double radius) {
  PathRequestMsg r;
  r.id = id;
  r.query = {start, goal, radius, 0.02};
  return r;
}

void ExpectSameReply(const PathReplyMsg& a, const PathReplyMsg& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.status, b.status) << a.message << " | " << b.message;
  EXPECT_EQ(a.length, b.length);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
}

TEST_F(CairndTest, TwoClientsGetTheEmbeddedAnswerForPublishedCraters) {
  StartServer({"--empty"});
  const auto craters = cairn::testing::RandomCraterField(21, 15, 60.0, 1.5, 6.0);
  auto publisher = Client();
  {
    const auto st = publisher->PublishCraters("runway", 5, craters);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  ASSERT_TRUE(server_.WaitForOutput("crater set version 5 installed", 15s)) << server_.output();

  World embedded;
  ASSERT_TRUE(embedded.SetCraters(craters, 5).ok());
  std::vector<PathRequestMsg> requests;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5, 65);
  for (int i = 0; i < 12; ++i)
    requests.push_back(Request("two-" + std::to_string(i), {u(rng), u(rng)}, {u(rng), u(rng)}, 0.9));

  auto run = [&](int offset, std::vector<PathReplyMsg>* out) {
    auto client = Client();
    ASSERT_TRUE(cairn::testing::IsOk(client->WaitForServer(15s)));
    for (size_t i = offset; i < requests.size(); i += 2) {
      std::string e;
      auto reply = client->Call<PathQuery>(requests[i], 15s);
      ASSERT_TRUE(reply) << reply.message();
      out->push_back(*reply);
    }
  };
  std::vector<PathReplyMsg> a, b;
  std::thread ta(run, 0, &a), tb(run, 1, &b);
  ta.join();
  tb.join();
  ASSERT_EQ(a.size() + b.size(), requests.size());
  int ok = 0;
  for (const auto* list : {&a, &b}) {
    for (const PathReplyMsg& reply : *list) {
      const int index = std::stoi(reply.id.substr(4));
      const PathReplyMsg expected = HandlePath(requests[index], embedded);
      ExpectSameReply(reply, expected);
      ok += reply.status == QueryStatus::kOk;
    }
  }
  EXPECT_GT(ok, 4);  // the field is not so dense that nothing is reachable
}

TEST_F(CairndTest, HostileRequestsGetInvalidRequestAndTheServiceKeepsAnswering) {
  StartServer();
  auto client = Client();
  ASSERT_TRUE(cairn::testing::IsOk(client->WaitForServer(15s)));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<PathRequestMsg> hostile;
  hostile.push_back(Request("nan-start", {nan, 0}, {30, 30}, 2.45));
  hostile.push_back(Request("inf-radius", {0, 0}, {30, 30}, std::numeric_limits<double>::infinity()));
  hostile.push_back(Request("neg-radius", {0, 0}, {30, 30}, -1));
  PathRequestMsg bowtie = Request("self-intersecting", {0, 0}, {30, 30}, 1);
  bowtie.craters = std::vector<Ring>{{{10, 10}, {20, 20}, {20, 10}, {10, 20}}};
  hostile.push_back(bowtie);
  PathRequestMsg empty = Request("empty-polygon", {0, 0}, {30, 30}, 1);
  empty.craters = std::vector<Ring>{Ring{}};
  hostile.push_back(empty);
  PathRequestMsg nan_vertex = Request("nan-vertex", {0, 0}, {30, 30}, 1);
  nan_vertex.craters = std::vector<Ring>{{{10, 10}, {nan, 20}, {20, 10}}};
  hostile.push_back(nan_vertex);
  // Past the work limit of 200,000 vertices in all, though each ring fits the wire's bound:
  // cairnd refuses it (a ring of a million is refused before it is sent: see below).
  PathRequestMsg huge = Request("too-many-vertices", {0, 0}, {30, 30}, 1);
  auto circle = [](double cx, int n) {
    Ring ring;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      ring.push_back({cx + 5 * std::cos(a), 15 + 5 * std::sin(a)});
    }
    return ring;
  };
  huge.craters = std::vector<Ring>{circle(10, 100001), circle(25, 100001)};
  hostile.push_back(std::move(huge));
  PathRequestMsg million = Request("million-vertices", {0, 0}, {30, 30}, 1);
  million.craters = std::vector<Ring>{circle(15, 1000000)};
  auto unsent = client->Call<PathQuery>(million, 60s);
  ASSERT_FALSE(unsent) << "a request past the wire's bound was sent";
  EXPECT_NE(unsent.message().find("craters[0] has 1000000 entries, more than its maximum of 200000"), std::string::npos)
      << unsent.message();

  for (const PathRequestMsg& r : hostile) {
    std::string error;
    auto reply = client->Call<PathQuery>(r, 60s);
    ASSERT_TRUE(reply) << r.id << ": " << reply.message();
    EXPECT_EQ(reply->id, r.id);
    EXPECT_EQ(reply->status, QueryStatus::kInvalidRequest) << r.id;
    EXPECT_FALSE(reply->message.empty()) << r.id;
    EXPECT_TRUE(reply->path.empty());
  }
  // Still serving, and still with the bundled crater set.
  std::string error;
  auto ok = client->Call<PathQuery>(Request("after", {0, 0}, {30.48, 30.48}, 2.45), 15s);
  ASSERT_TRUE(ok) << ok.message();
  EXPECT_EQ(ok->status, QueryStatus::kOk) << ok->message;
}

TEST_F(CairndTest, InvalidCraterSetIsRejectedAndTheMapIsUnchanged) {
  StartServer();
  auto client = Client();
  std::string error;
  auto before = client->Call<PathQuery>(Request("before", {0, 0}, {30.48, 30.48}, 2.45), 15s);
  ASSERT_TRUE(before) << before.message();
  ASSERT_TRUE(client->PublishCraters("runway", 7, {{{0, 0}, {2, 2}, {2, 0}, {0, 2}}}).ok());
  ASSERT_TRUE(server_.WaitForOutput("rejected crater set version 7", 15s)) << server_.output();
  EXPECT_NE(server_.output().find("self-intersecting"), std::string::npos);
  auto after = client->Call<PathQuery>(Request("before", {0, 0}, {30.48, 30.48}, 2.45), 15s);
  ASSERT_TRUE(after) << after.message();
  ExpectSameReply(*before, *after);
}

TEST_F(CairndTest, LateJoinerReceivesTheCraterSet) {
  StartServer();
  std::this_thread::sleep_for(200ms);
  auto client = Client();  // joins after the server published
  auto craters = client->WaitCraters(1, 15s);
  ASSERT_TRUE(craters);
  auto data = LoadRunway(DefaultRunwayDir());
  ASSERT_TRUE(data) << data.message();
  ASSERT_EQ(craters->size(), data->craters.size());
  for (size_t i = 0; i < craters->size(); ++i) EXPECT_EQ((*craters)[i].size(), data->craters[i].size());
}

TEST_F(CairndTest, EveryUdpSocketIsBoundToLoopback) {
  StartServer();
  // Sockets owned by cairnd, by inode.
  std::vector<std::string> inodes;
  const std::string fd_dir = "/proc/" + std::to_string(server_.pid()) + "/fd";
  DIR* dir = opendir(fd_dir.c_str());
  ASSERT_NE(dir, nullptr);
  while (dirent* e = readdir(dir)) {
    char target[256] = {0};
    const std::string link = fd_dir + "/" + e->d_name;
    if (readlink(link.c_str(), target, sizeof target - 1) > 0 &&
        std::string(target).rfind("socket:[", 0) == 0)
      inodes.push_back(std::string(target).substr(8, std::string(target).size() - 9));
  }
  closedir(dir);
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::getline(udp, line);
  int found = 0;
  while (std::getline(udp, line)) {
    std::istringstream ss(line);
    std::string slot, local, remote, st, queues, tr, retr, uid, timeout, inode;
    ss >> slot >> local >> remote >> st >> queues >> tr >> retr >> uid >> timeout >> inode;
    if (std::find(inodes.begin(), inodes.end(), inode) == inodes.end()) continue;
    ++found;
    EXPECT_EQ(local.substr(0, 8), "0100007F") << "cairnd UDP socket bound to " << local;
  }
  EXPECT_GE(found, 2);  // metatraffic and user traffic
}

// cairnd used to log Fast DDS's "All whitelist interfaces were filtered out" and then "cairnd
// ready" with no usable transport; it now refuses to start, naming the address.
TEST(CairndCliTest, AnInterfaceTheHostLacksStopsCairndBeforeReady) {
  testing::CairndProcess p;
  EXPECT_FALSE(p.Start({"--domain", std::to_string(TestDomain()), "--profile", "deployment", "--interface", "192.0.2.1"},
                       15s));
  EXPECT_NE(p.output().find("interface 192.0.2.1 is not an address of this host"), std::string::npos) << p.output();
  EXPECT_EQ(p.output().find("cairnd ready"), std::string::npos) << p.output();
}

TEST_F(CairndTest, SigintStopsCleanly) {
  StartServer();
  EXPECT_EQ(server_.Stop(SIGINT, 10s), 0) << server_.output();
  EXPECT_NE(server_.output().find("cairnd stopped"), std::string::npos);
}

TEST(CairnCliTest, QueryServerMatchesEmbedded) {
  testing::CairndProcess server;
  ASSERT_TRUE(server.Start({"--domain", std::to_string(TestDomain())}, 15s)) << server.output();
  const std::string request = "/tmp/cairn_cli_" + std::to_string(getpid()) + ".json";
  std::ofstream(request) << R"({"type":"path","id":"cli-1","start":[0,0],"goal":[30.48,30.48],)"
                         << R"("robot_radius":2.45})";
  auto run = [&](const std::string& extra) {
    const std::string cmd = std::string(CAIRN_PATH) + " query " + extra + " " + request;
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    EXPECT_EQ(pclose(p), 0) << cmd << "\n" << out;
    return out;
  };
  const std::string embedded = run("");
  const std::string remote = run("--server --domain " + std::to_string(TestDomain()));
  EXPECT_EQ(embedded, remote);
  PathReplyMsg reply;
  {
    const auto st = ParsePathReply(embedded, &reply);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  EXPECT_EQ(reply.id, "cli-1");
  EXPECT_EQ(reply.status, QueryStatus::kOk);
  std::remove(request.c_str());
  EXPECT_EQ(server.Stop(SIGTERM, 10s), 0);
}


TEST_F(CairndTest, StewartQueriesOverDdsMatchEmbeddedAndRejectBadInput) {
  StartServer();
  auto client = Client();
  const auto platform = geometry::SpaceEmulatorPlatform();
  std::string error;

  StewartCheckRequestMsg check;
  check.id = "check-1";
  check.platform = {"space_emulator", platform};
  geometry::PlatformTrajectory t;
  t.from = platform.home;
  t.to = platform.home;
  t.to.p_BP.z() += 0.6;
  t.duration = 2.0;
  t.accel_time = 0.5;
  check.trajectory = t;
  auto remote = client->Call<StewartCheckQuery>(check, 15s);
  ASSERT_TRUE(remote) << remote.message();
  const auto local = HandleStewartCheck(check);
  EXPECT_EQ(remote->id, "check-1");
  EXPECT_EQ(remote->status, QueryStatus::kOk);
  EXPECT_FALSE(remote->feasible);
  ASSERT_EQ(remote->violations.size(), local.violations.size());
  EXPECT_EQ(remote->violations[0].time, local.violations[0].time);
  EXPECT_EQ(remote->leg_lengths, local.leg_lengths);

  StewartFkRequestMsg fk;
  fk.id = "fk-1";
  fk.platform = {"space_emulator", platform};
  geometry::PlatformPose pose = platform.home;
  pose.p_BP.x() += 0.05;
  pose.rpy.y() = 0.1;
  const auto legs = geometry::LegLengths(platform, pose);
  fk.leg_lengths.assign(legs.data(), legs.data() + 6);
  auto fk_reply = client->Call<StewartFkQuery>(fk, 15s);
  ASSERT_TRUE(fk_reply) << fk_reply.message();
  ASSERT_EQ(fk_reply->status, QueryStatus::kOk) << fk_reply->message;
  EXPECT_LT((fk_reply->poses[0].pose.p_BP - pose.p_BP).norm(), 1e-9);

  // Bad input: each gets INVALID_REQUEST with a message; the service keeps answering.
  StewartFkRequestMsg five = fk;
  five.id = "five-legs";
  five.leg_lengths.pop_back();
  StewartFkRequestMsg unknown = fk;
  unknown.id = "unknown-preset";
  unknown.platform.preset = "no_such_platform";
  StewartCheckRequestMsg nan_pose = check;
  nan_pose.id = "nan-pose";
  nan_pose.trajectory.reset();
  nan_pose.pose = platform.home;
  nan_pose.pose->rpy.x() = std::nan("");
  StewartCheckRequestMsg collinear = nan_pose;
  collinear.id = "collinear";
  collinear.pose = platform.home;
  collinear.platform.preset.clear();
  for (int i = 0; i < 6; ++i) collinear.platform.platform.p_BBi[i] = Eigen::Vector3d(0.1 * i, 0, 0);
  for (const auto& r : {five, unknown}) {
    auto reply = client->Call<StewartFkQuery>(r, 15s);
    ASSERT_TRUE(reply) << reply.message();
    EXPECT_EQ(reply->id, r.id);
    EXPECT_EQ(reply->status, QueryStatus::kInvalidRequest) << r.id;
    EXPECT_FALSE(reply->message.empty());
  }
  for (const auto& r : {nan_pose, collinear}) {
    auto reply = client->Call<StewartCheckQuery>(r, 15s);
    ASSERT_TRUE(reply) << reply.message();
    EXPECT_EQ(reply->status, QueryStatus::kInvalidRequest) << r.id;
    EXPECT_FALSE(reply->message.empty());
  }
  StewartFkRequestMsg unreachable = fk;
  unreachable.id = "unreachable";
  unreachable.leg_lengths.assign(6, 0.01);
  auto none = client->Call<StewartFkQuery>(unreachable, 15s);
  ASSERT_TRUE(none) << none.message();
  EXPECT_EQ(none->status, QueryStatus::kNoSolution);
  auto again = client->Call<StewartFkQuery>(fk, 15s);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, QueryStatus::kOk);
}


TEST_F(CairndTest, StewartCalibrateAndWorkspaceOverDdsMatchEmbedded) {
  StartServer();
  auto client = Client();
  std::string error;
  const auto nominal = geometry::CalibrationStudyPlatform();
  geometry::CampaignOptions options;
  options.poses = 10;
  const auto campaign = geometry::SimulateCampaign(nominal, options);
  StewartCalibrateRequestMsg cal;
  cal.id = "cal-1";
  cal.platform = {"calibration_study", nominal};
  cal.measurements = campaign.measurements;
  auto remote = client->Call<StewartCalibrateQuery>(cal, 30s);
  ASSERT_TRUE(remote) << remote.message();
  ASSERT_EQ(remote->status, QueryStatus::kOk) << remote->message;
  const auto local = HandleStewartCalibrate(cal);
  EXPECT_EQ(remote->params.ToVector(), local.params.ToVector());
  EXPECT_LT((remote->params.ToVector() - campaign.truth.ToVector()).norm(), 1e-8);

  StewartCalibrateRequestMsg too_few = cal;
  too_few.id = "cal-few";
  too_few.measurements.resize(3);
  auto rejected = client->Call<StewartCalibrateQuery>(too_few, 30s);
  ASSERT_TRUE(rejected) << rejected.message();
  EXPECT_EQ(rejected->status, QueryStatus::kInvalidRequest);

  StewartWorkspaceRequestMsg ws;
  ws.id = "ws-1";
  ws.platform = {"space_emulator", geometry::SpaceEmulatorPlatform()};
  ws.resolution = 0.1;
  ws.orientation_at = ws.platform.platform.home.p_BP;
  auto remote_ws = client->Call<StewartWorkspaceQuery>(ws, 30s);
  ASSERT_TRUE(remote_ws) << remote_ws.message();
  const auto local_ws = HandleStewartWorkspace(ws);
  ASSERT_EQ(remote_ws->status, QueryStatus::kOk);
  EXPECT_EQ(remote_ws->grid.count, local_ws.grid.count);
  EXPECT_GT(remote_ws->grid.count, 0);
  ASSERT_TRUE(remote_ws->orientation_range);
  EXPECT_EQ(remote_ws->orientation_range->max_angle, local_ws.orientation_range->max_angle);
}


TEST_F(CairndTest, TrackingQueriesOverDdsMatchEmbedded) {
  StartServer();
  auto client = Client();
  std::string error;
  auto a = client->Call<ArcLengthQuery>({"arc", 0.4 * perception::RiceMeanFactor(2.5), std::sqrt(1.32)}, 15s);
  ASSERT_TRUE(a) << a.message();
  EXPECT_EQ(a->status, QueryStatus::kOk);
  EXPECT_NEAR(a->s0, 1.0, 1e-9);
  PredictRequestMsg p;
  p.id = "pred";
  for (int k = 0; k < 60; ++k) {
    const double t = k / 60.0, ang = 0.3 * t;
    p.samples.push_back({t, {0.5 * std::cos(ang), 0.5 * std::sin(ang), 0.0}});
  }
  p.horizon = 0.5;
  auto remote = client->Call<PredictQuery>(p, 15s);
  ASSERT_TRUE(remote) << remote.message();
  const auto local = HandlePredict(p);
  EXPECT_EQ(remote->prediction.position, local.prediction.position);
  EXPECT_EQ(remote->prediction.curvature, local.prediction.curvature);
  auto bad = client->Call<ArcLengthQuery>({"bad", -1, 1}, 15s);
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, QueryStatus::kInvalidRequest);
}


TEST_F(CairndTest, TrackPointsBecomeTracksOnCairnTracks) {
  StartServer();
  auto client = Client();
  const double R = 0.5, v = 0.15;
  Tracker local;
  std::optional<TrackMsg> expected;
  for (int k = 0; k < 60; ++k) {
    const double t = k / 60.0, a = v * t / R;
    const Eigen::Vector3d p(R * std::cos(a), R * std::sin(a), 0.05);
    {
    const auto st = client->PublishTrackPoint("train", t, p);
    ASSERT_TRUE(st.ok()) << st.message();
  }
    if (auto m = local.Add("train", t, p); m && m->has_value()) expected = **m;
  }
  // A point out of time order is rejected by cairnd (logged) and does not disturb the track.
  ASSERT_TRUE(client->PublishTrackPoint("train", 0.5, Eigen::Vector3d(9, 9, 9)).ok());
  auto track = client->WaitTrack("train", 60, 15s);
  ASSERT_TRUE(track);
  ASSERT_TRUE(expected);
  EXPECT_EQ(track->samples, 60);
  EXPECT_EQ(track->position, expected->position);
  EXPECT_NEAR(track->curvature, 1 / R, 0.05 / R);
  EXPECT_NEAR(track->velocity.head<2>().norm(), v, 0.01);
  ASSERT_TRUE(server_.WaitForOutput("not later than the previous one", 5s)) << server_.output();
}

// Tracks become moving obstacles of cairnd's world model: a path query with use_tracks keeps
// clear of the walker's predicted footprint, the same query without it walks straight through.
TEST_F(CairndTest, PathQueriesAvoidTrackedMovingObstacles) {
  StartServer({"--empty"});
  auto client = Client();
  std::string error;
  std::mt19937 rng(6);
  std::normal_distribution<double> noise(0.0, 0.005);
  for (int k = 0; k < 60; ++k) {
    const double t = k / 60.0;
    const Eigen::Vector3d p(10 + noise(rng), -4 + 1.2 * t + noise(rng), 0.9);
    {
    const auto st = client->PublishTrackPoint("walker", t, p);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  }
  auto track = client->WaitTrack("walker", 60, 15s);
  ASSERT_TRUE(track);
  PathRequestMsg r = Request("cross", {0, 0}, {20, 0}, 0.5);
  r.moving_horizon = 8;
  auto straight = client->Call<PathQuery>(r, 15s);
  ASSERT_TRUE(straight) << straight.message();
  EXPECT_NEAR(straight->length, 20.0, 1e-9);
  r.use_tracks = true;
  r.track_radius = 0.6;
  auto around = client->Call<PathQuery>(r, 15s);
  ASSERT_TRUE(around) << around.message();
  ASSERT_EQ(around->status, QueryStatus::kOk) << around->message;
  EXPECT_GT(around->length, 20.0 + 1e-3);
  MovingObstacleMsg m;
  m.position = track->position;
  m.velocity = track->velocity;
  m.curvature = track->curvature;
  m.radius = 0.6;
  for (double t = 0; t <= 8; t += 0.05) {
    const Eigen::Vector3d c = PredictMovingObstacle(m, t);
    for (size_t i = 0; i + 1 < around->path.size(); ++i)
      EXPECT_GE(geometry::SegmentSegmentDistance(around->path[i], around->path[i + 1], {c.x(), c.y()}, {c.x(), c.y()}),
                1.1 - 1e-6);
  }
}


// cairnd's answer to docs example `name` is OK and equals the embedded answer (Answer<Q>), field
// for field in the JSON form.
template <typename Q>
void ExpectServedEqualsEmbedded(DdsClient& client, const std::string& name) {
  typename Q::Request r;
  ASSERT_TRUE(cairn::testing::IsOk(Q::ParseJson(cairn::testing::DocsExample(name), &r))) << name;
  auto remote = client.Call<Q>(r, 20s);
  ASSERT_TRUE(remote) << name << ": " << remote.message();
  EXPECT_EQ(remote->status, QueryStatus::kOk) << name << ": " << remote->message;
  EXPECT_EQ(Q::ToJson(*remote), Q::ToJson(Answer<Q>(r, QueryContext{}))) << name;
}

// cairnd refuses `r` as INVALID_REQUEST, echoing its id, with `needle` in its message.
template <typename Q>
void ExpectServedRefusal(DdsClient& client, const typename Q::Request& r, const std::string& needle = "") {
  auto remote = client.Call<Q>(r, 20s);
  ASSERT_TRUE(remote) << r.id << ": " << remote.message();
  EXPECT_EQ(remote->id, r.id);
  EXPECT_EQ(remote->status, QueryStatus::kInvalidRequest) << r.id << ": " << remote->message;
  EXPECT_NE(remote->message.find(needle), std::string::npos) << remote->message;
}

// Every arm query answered by cairnd equals the embedded answer, field for field in the JSON form.
TEST_F(CairndTest, ArmQueriesOverDdsMatchEmbeddedAndRejectBadInput) {
  StartServer({"--empty"});
  auto client = Client();
  ExpectServedEqualsEmbedded<GinvQuery>(*client, "ginv.json");
  ExpectServedEqualsEmbedded<StateTransferQuery>(*client, "state_transfer_1b1.json");
  ExpectServedEqualsEmbedded<NullSpaceStepQuery>(*client, "null_space_step_rr1207.json");
  for (const char* name : {"singularity_rrrp.json", "singularity_stanford.json"})
    ExpectServedEqualsEmbedded<SingularityQuery>(*client, name);
  ExpectServedEqualsEmbedded<WorkspaceMapQuery>(*client, "workspace_map_laser_tracker.json");
  ExpectServedEqualsEmbedded<InterceptQuery>(*client, "predict_intercept_arm.json");
  // Bad input: clear INVALID_REQUEST, id echoed, and the service keeps answering.
  GinvRequestMsg ginv;
  ginv.id = "indefinite";
  ginv.matrix = Eigen::MatrixXd::Identity(2, 3);
  ginv.metric_domain = -Eigen::MatrixXd::Identity(3, 3);
  ExpectServedRefusal<GinvQuery>(*client, ginv);
  ginv.metric_domain = Eigen::MatrixXd::Identity(2, 2);  // wrong size
  ExpectServedRefusal<GinvQuery>(*client, ginv);
  SingularityRequestMsg no_joints;
  no_joints.id = "no-joints";
  no_joints.q = Eigen::VectorXd();
  ExpectServedRefusal<SingularityQuery>(*client, no_joints, "no joints");
  NullSpaceStepRequestMsg nan_q;
  ASSERT_TRUE(cairn::testing::IsOk(ParseNullSpaceStepRequest(cairn::testing::DocsExample("null_space_step_rr1207.json"), &nan_q)));
  nan_q.id = "nan-q";
  nan_q.q[2] = std::numeric_limits<double>::quiet_NaN();
  ExpectServedRefusal<NullSpaceStepQuery>(*client, nan_q, "q[2]");
  StateTransferRequestMsg metric;
  ASSERT_TRUE(cairn::testing::IsOk(ParseStateTransferRequest(cairn::testing::DocsExample("state_transfer_1b1.json"), &metric)));
  metric.id = "non-square-metric";
  metric.metric_state = Eigen::MatrixXd::Identity(4, 3);
  ExpectServedRefusal<StateTransferQuery>(*client, metric);
  ExpectServedEqualsEmbedded<SingularityQuery>(*client, "singularity_stanford.json");  // still answering
}


std::vector<std::pair<std::string, SensorSample>> MapStream(int n) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::pair<std::string, SensorSample>> out;
  for (int k = 0; k < n; ++k) {
    SensorSample s;
    s.t = 0.1 * k;
    if (k % 5 == 4) {
      s.kind = SampleKind::kSonar;
      s.sonar.reading = {{0, 0, 0.3}, Eigen::Vector3d(1, 0.3 * u(rng), 0).normalized(), 2.5 + u(rng)};
    } else if (k % 9 == 7) {
      s.kind = SampleKind::kSkin;
      s.skin.hits.push_back({3, 0, 2, {0.5, 0.5 + 0.01 * k, 0.5}, {0, 0, 1}, 0.2, true});
    } else {
      s.kind = SampleKind::kCloud;
      s.cloud.origin = Eigen::Vector3d(0, 0.02 * k, 0.5);
      for (int i = 0; i < 300; ++i) s.cloud.points.emplace_back(3 + 0.05 * (k % 6), float(2 * u(rng)), float(0.5 + 0.5 * u(rng)));
    }
    out.push_back({"s" + std::to_string(k), s});
  }
  return out;
}

// Runs `cairn ARGS`; its exit code and what it printed (stderr too unless `stdout_only`).
std::pair<int, std::string> RunCli(const std::string& args, bool stdout_only = false) {
  const std::string cmd = std::string(CAIRN_PATH) + " " + args + (stdout_only ? " 2>/dev/null" : " 2>&1");
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// `cairn stereo --cloud`: Cones matched, turned into a left-camera cloud, voxel-filtered and
// outlier-filtered by PCL; the file holds what the JSON says, every point in front of the camera
// and at the depth of its disparity's range. Bad camera options are refused before matching.
TEST(CairnCliTest, StereoWritesAFilteredPointCloud) {
  const std::string d = std::string(CAIRN_SOURCE_DIR) + "/data/external/middlebury/cones/";
  const std::string pcd = ::testing::TempDir() + "/cones_" + std::to_string(getpid()) + ".pcd";
  const std::string base = "stereo " + d + "cones_left.png " + d + "cones_right.png --max-disparity 64 --out " +
                           ::testing::TempDir() + "/cones.pfm --cloud " + pcd;
  // Middlebury 2003 quarter-size: f = 3740 px / 4 ~ 935 px is the full-size focal over 4; B = 0.16 m.
  auto [code, out] = RunCli(base + " --focal 935 --baseline 0.16 --voxel 0.1 --outlier-k 8 --outlier-std 1");
  ASSERT_EQ(code, 0) << out;
  const auto j = nlohmann::json::parse(out.substr(out.find('{')));
  const auto& c = j["cloud"];
  // One point per matched pixel (a match at disparity 0 has no depth and no point).
  EXPECT_LE(c["points"].get<int>(), j["matches"].get<int>());
  EXPECT_GE(c["points"].get<int>(), j["matches"].get<int>() * 99 / 100);
  EXPECT_LT(c["after_voxel"].get<int>(), c["points"].get<int>());
  EXPECT_LT(c["after_outliers"].get<int>(), c["after_voxel"].get<int>());
  EXPECT_GT(c["after_outliers"].get<int>(), c["after_voxel"].get<int>() / 2);
  // A leaf too small for the cloud's extent (disparity 1 px = 150 m away) is refused, not skipped.
  auto [code4, out4] = RunCli(base + " --focal 935 --baseline 0.16 --voxel 0.01");
  EXPECT_NE(code4, 0);
  EXPECT_NE(out4.find("2^31"), std::string::npos) << out4;
  auto pts = perception::ReadPointCloud(pcd);
  ASSERT_TRUE(pts) << pts.message();
  EXPECT_EQ(static_cast<int>(pts->size()), c["after_outliers"].get<int>());
  const double z_min = 935 * 0.16 / 64, z_max = 935 * 0.16 / 1;  // disparities 1..64 px
  for (const auto& p : *pts) {
    EXPECT_GE(p.z(), z_min - 0.01);
    EXPECT_LE(p.z(), z_max + 0.01);
  }
  // --cloud without --out writes the cloud only, nothing into ./out/ (it wrote disparity.pfm).
  const std::string cwd = ::testing::TempDir() + "/stereo_cwd_" + std::to_string(getpid());
  std::filesystem::create_directories(cwd);
  const std::string only_cloud = "cd " + cwd + " && " + CAIRN_PATH + " stereo " + d + "cones_left.png " + d +
                                 "cones_right.png --max-disparity 64 --cloud c.pcd --focal 935 --baseline 0.16 > /dev/null";
  EXPECT_EQ(std::system(only_cloud.c_str()), 0) << only_cloud;
  EXPECT_TRUE(std::filesystem::exists(cwd + "/c.pcd"));
  EXPECT_FALSE(std::filesystem::exists(cwd + "/out")) << "a disparity image was written unasked";
  auto [code2, out2] = RunCli(base + " --baseline 0.16");
  EXPECT_NE(code2, 0);
  EXPECT_NE(out2.find("--focal"), std::string::npos) << out2;
  auto [code3, out3] = RunCli(base + " --focal 935 --baseline 0.16 --voxel -1");
  EXPECT_NE(code3, 0);
  EXPECT_NE(out3.find("voxel_leaf"), std::string::npos) << out3;
  std::remove(pcd.c_str());
}

Status Publish(DdsClient& c, const std::string& id, const SensorSample& s) {
  switch (s.kind) {
    case SampleKind::kCloud: return c.PublishCloud(id, s.t, s.cloud);
    case SampleKind::kSonar: return c.PublishSonar(id, s.t, s.sonar);
    case SampleKind::kSkin: return c.PublishSkin(id, s.t, s.skin);
    default: return Error{"not a sensor sample"};
  }
}

std::string FreshDataDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid());
  std::filesystem::remove_all(d);
  return d;
}

// Sensors stream into cairnd over DDS; a second client reads the map back and gets exactly what an
// offline `cairn build-map` of cairnd's sensor log produces. Bad samples are refused and change
// nothing; map queries over DDS answer like the embedded ones.
TEST_F(CairndTest, StreamedSensorsGiveTheMapOfAnOfflineBuildOfTheLog) {
  const std::string dir = FreshDataDir("stream");
  StartServer({"--empty", "--data-dir", dir});
  auto sensors = Client();
  std::string error;
  const auto stream = MapStream(40);
  for (const auto& [id, s] : stream) {
    {
    const auto st = Publish(*sensors, id, s);
    ASSERT_TRUE(st.ok()) << st.message();
  }
    auto ack = sensors->WaitAck(id, 15s);
    ASSERT_TRUE(ack) << id;
    EXPECT_TRUE(ack->accepted) << ack->message;
  }
  SensorSample bad;
  bad.kind = SampleKind::kCloud;
  bad.cloud.points = {{1, std::numeric_limits<float>::quiet_NaN(), 0}};
  ASSERT_TRUE(sensors->PublishCloud("bad-cloud", 9, bad.cloud).ok());
  auto nack = sensors->WaitAck("bad-cloud", 15s);
  ASSERT_TRUE(nack);
  EXPECT_FALSE(nack->accepted);
  EXPECT_NE(nack->message.find("not finite"), std::string::npos) << nack->message;
  SonarSample bad_sonar;
  bad_sonar.reading.range = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(sensors->PublishSonar("bad-sonar", 9, bad_sonar).ok());
  auto nack2 = sensors->WaitAck("bad-sonar", 15s);
  ASSERT_TRUE(nack2);
  EXPECT_FALSE(nack2->accepted);

  auto reader = Client();
  auto map = reader->Map(20s);
  ASSERT_TRUE(map) << map.message();
  EXPECT_EQ(map->seq, 40u);
  EXPECT_EQ(map->resolution, 0.1);
  const std::string out = dir + "/offline.bt";
  const std::string cmd = std::string(CAIRN_PATH) + " build-map " + dir + "/sensors.cairnlog --out " + out +
                          " --quiet > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream f(out, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(map->bytes, ss.str());
  // map_query over DDS = embedded on the offline map.
  MapQueryRequestMsg q;
  q.kind = "raycast";
  q.point = Eigen::Vector3d(0, 0, 0.5);
  q.direction = Eigen::Vector3d(1, 0, 0);
  q.max_range = 10;
  q.map = out;
  auto remote = reader->Call<MapQueryQuery>(q, 15s);
  ASSERT_TRUE(remote) << remote.message();
  const auto local = HandleMapQueryFile(q);
  EXPECT_EQ(remote->status, QueryStatus::kOk) << remote->message;
  EXPECT_TRUE(remote->hit);
  EXPECT_EQ(remote->hit, local.hit);
  EXPECT_LT((remote->hit_point - local.hit_point).norm(), 1e-9);
  q.kind = "bogus";
  remote = reader->Call<MapQueryQuery>(q, 15s);
  ASSERT_TRUE(remote) << remote.message();
  EXPECT_EQ(remote->status, QueryStatus::kInvalidRequest);
}

// `cairn record` captures the live sensor topics; an offline build of its log is the map cairnd
// serves to a second client.
TEST_F(CairndTest, RecordedLogRebuildsTheServedMap) {
  const std::string dir = FreshDataDir("record");
  std::filesystem::create_directories(dir);
  StartServer({"--empty"});
  const std::string log = dir + "/rec.cairnlog";
  const auto stream = MapStream(12);
  const std::string cmd = std::string(CAIRN_PATH) + " record --domain " + std::to_string(TestDomain()) + " --out " +
                          log + " --seconds 60 --max-samples " + std::to_string(stream.size()) + " 2>/dev/null";
  FILE* recorder = popen(cmd.c_str(), "r");
  ASSERT_TRUE(recorder);
  auto sensors = Client();
  // cairnd and the recorder must both be subscribed before anything is sent (volatile topics).
  for (const char* kind : {"pointcloud", "ultrasonic", "skin"})
    ASSERT_TRUE(cairn::testing::IsOk(sensors->WaitForSensorReaders(kind, 2, 60s))) << kind;
  for (const auto& [id, s] : stream) {
    {
    const auto st = Publish(*sensors, id, s);
    ASSERT_TRUE(st.ok()) << st.message();
  }
    auto ack = sensors->WaitAck(id, 15s);
    ASSERT_TRUE(ack && ack->accepted) << id;
  }
  char buf[256] = {0};
  std::string out;
  while (fgets(buf, sizeof buf, recorder)) out += buf;
  EXPECT_EQ(pclose(recorder), 0);
  const auto recorded = nlohmann::json::parse(out, nullptr, false);
  ASSERT_FALSE(recorded.is_discarded()) << out;
  EXPECT_EQ(recorded["samples"], 12) << out;
  EXPECT_EQ(recorded["crater_sets"], 1) << "the (empty) crater set cairnd served: " << out;
  EXPECT_EQ(recorded["lost"], 0) << out;
  EXPECT_EQ(recorded["rejected"], 0) << out;
  auto reader = Client();
  auto map = reader->Map(20s);
  ASSERT_TRUE(map) << map.message();
  perception::WorldModel offline(0.1);
  auto built = BuildMapFromLog(log, &offline, nullptr);
  ASSERT_TRUE(built) << built.message();
  EXPECT_EQ(built->applied, 13);  // 12 samples and the crater set
  EXPECT_EQ(map->bytes, offline.BinaryBytes());
}

// `cairn record` beside `cairn play` of the bundled log at full rate (issue "Second contact",
// item 4: 99 of 484 recorded, no warning): every sample and the log's crater set are recorded,
// nothing is lost, and the recording rebuilds the map cairnd serves.
TEST_F(CairndTest, RecordingBesideAFullRatePlayKeepsEverySample) {
  const std::string dir = FreshDataDir("record_full_rate");
  std::filesystem::create_directories(dir);
  StartServer({"--empty", "--data-dir", dir + "/cairnd"});
  const std::string log = dir + "/rec.cairnlog";
  auto bundled = ReadSensorLog(std::string(CAIRN_SOURCE_DIR) + "/data/world/sensors.cairnlog");
  ASSERT_TRUE(bundled) << bundled.message();
  const auto sensor_samples = std::count_if(bundled->samples.begin(), bundled->samples.end(),
                                            [](const SensorSample& s) { return s.kind != SampleKind::kCraters; });
  const std::string domain = " --domain " + std::to_string(TestDomain());
  const std::string cmd = std::string(CAIRN_PATH) + " record" + domain + " --out " + log +
                          " --seconds 120 --max-samples " + std::to_string(sensor_samples) + " 2>/dev/null";
  FILE* recorder = popen(cmd.c_str(), "r");
  ASSERT_TRUE(recorder);
  auto probe = Client();
  for (const char* kind : {"pointcloud", "ultrasonic", "skin"})
    ASSERT_TRUE(cairn::testing::IsOk(probe->WaitForSensorReaders(kind, 2, 60s))) << kind;
  // The play waits for both readers (cairnd and the recorder): it used to wait for cairnd only,
  // and once (2026-12-25, -j3) the recorder matched the play's writers after the last sample.
  auto [code, played] = RunCli("play " + std::string(CAIRN_SOURCE_DIR) + "/data/world/sensors.cairnlog --rate 0 --readers 2" +
                                   domain,
                               true);
  ASSERT_EQ(code, 0) << played;
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, recorder)) out += buf;
  EXPECT_EQ(pclose(recorder), 0) << out;
  const auto recorded = nlohmann::json::parse(out, nullptr, false);
  ASSERT_FALSE(recorded.is_discarded()) << out;
  EXPECT_EQ(recorded["samples"], sensor_samples) << out;
  EXPECT_GE(recorded["crater_sets"].get<int>(), 1) << out;
  EXPECT_EQ(recorded["lost"], 0) << out;
  EXPECT_EQ(recorded["rejected"], 0) << out;
  auto map = probe->Map(20s);
  ASSERT_TRUE(map) << map.message();
  perception::WorldModel offline(0.1);
  auto built = BuildMapFromLog(log, &offline, nullptr);
  ASSERT_TRUE(built) << built.message();
  EXPECT_EQ(built->skipped, 0);
  EXPECT_EQ(offline.Stats().craters, 16) << "the log's crater set was recorded";
  EXPECT_EQ(map->bytes, offline.BinaryBytes());
}

// A stereo pair on cairn/sensors/stereo is matched by cairnd (Walsh, 2D/2) and lands in the map as
// the cloud of its disparities; malformed pairs are refused.
TEST_F(CairndTest, StereoPairsBecomeMapPoints) {
  StartServer({"--empty"});
  auto client = Client();
  std::string error;
  const std::string d = std::string(CAIRN_SOURCE_DIR) + "/data/external/middlebury/cones/";
  DdsClient::StereoPairMsg pair;
  auto L = LoadGrayPng(d + "cones_left.png");
  auto R = LoadGrayPng(d + "cones_right.png");
  ASSERT_TRUE(L && R) << error;
  pair.left = *L;
  pair.right = *R;
  pair.camera = {400, 0.16, 225, 187};
  pair.position = Eigen::Vector3d(0, 0, 1);
  {
    const auto st = client->PublishStereo("cones", 1.0, pair);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  auto ack = client->WaitAck("cones", 20s);
  ASSERT_TRUE(ack);
  EXPECT_TRUE(ack->accepted) << ack->message;
  MapQueryRequestMsg q;
  q.kind = "stats";
  auto stats = client->Call<MapQueryQuery>(q, 15s);
  ASSERT_TRUE(stats) << stats.message();
  EXPECT_GT(stats->stats.occupied_leaves, 1000u);
  EXPECT_EQ(stats->seq, 1u);
  pair.right.width = 10;  // malformed
  pair.right.data.resize(10 * pair.right.height);
  ASSERT_TRUE(client->PublishStereo("bad", 2.0, pair).ok());
  auto nack = client->WaitAck("bad", 20s);
  ASSERT_TRUE(nack);
  EXPECT_FALSE(nack->accepted);
  EXPECT_NE(nack->message.find("mono8"), std::string::npos) << nack->message;
}

// Path queries over the live map: a wall streamed into cairnd blocks the straight line; with
// use_map the path goes around it, clear of every wall voxel by the robot radius, and the
// embedded query on the map cairnd serves gives the same path.
// cairnd's served map, written to `bt` (for the embedded twin of a use_map query) and read back.
Result<perception::WorldModel> ServedMap(DdsClient& client, const std::string& bt) {
  auto map = client.Map(20s);
  if (!map) return map.error();
  std::ofstream(bt, std::ios::binary) << map->bytes;
  return perception::WorldModel::Read(bt);
}

TEST_F(CairndTest, PathQueriesAvoidTheLiveMapsObstacles) {
  const std::string dir = FreshDataDir("mappath");
  StartServer({"--empty", "--data-dir", dir});
  auto client = Client();
  std::string error;
  CloudSample wall;
  wall.origin = Eigen::Vector3d(0, 0, 0.5);
  for (double y = -1.5; y <= 1.5; y += 0.05)
    for (double z = 0.3; z <= 1.2; z += 0.05) wall.points.emplace_back(5.02f, float(y), float(z));
  {
    const auto st = client->PublishCloud("wall", 1.0, wall);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  auto ack = client->WaitAck("wall", 15s);
  ASSERT_TRUE(ack && ack->accepted);
  PathRequestMsg r = Request("straight", {0, 0}, {10, 0}, 0.3);
  auto straight = client->Call<PathQuery>(r, 20s);
  ASSERT_TRUE(straight) << straight.message();
  ASSERT_EQ(straight->status, QueryStatus::kOk) << straight->message;
  EXPECT_NEAR(straight->length, 10.0, 1e-9);  // the craters alone: nothing in the way
  r.id = "around";
  r.use_map = true;
  auto around = client->Call<PathQuery>(r, 20s);
  ASSERT_TRUE(around) << around.message();
  ASSERT_EQ(around->status, QueryStatus::kOk) << around->message;
  EXPECT_EQ(around->id, "around");
  EXPECT_NE(around->message.find("4 obstacles from the map"), std::string::npos) << around->message;  // 3 m of wall in 1 m tiles (y = -1.5 .. 1.5)
  EXPECT_GT(around->length, 10.2);
  // Clear of every occupied wall voxel: the hull covers each voxel's cell, grown by the radius.
  const std::string bt = dir + "/served.bt";
  auto served = ServedMap(*client, bt);
  ASSERT_TRUE(served) << served.message();
  int checked = 0;
  for (const auto& [c, size] : served->OccupiedLeaves()) {
    if (c.z() < 0.15 || c.z() > 2.0) continue;
    ++checked;
    for (size_t i = 0; i + 1 < around->path.size(); ++i) {
      const geometry::Vec2 v{c.x(), c.y()};
      EXPECT_GE(geometry::SegmentSegmentDistance(around->path[i], around->path[i + 1], v, v), 0.3 + 0.05 - 0.02)
          << "voxel " << c.transpose() << " segment " << i;
    }
  }
  EXPECT_GT(checked, 20);
  // Embedded on the served map: the same answer.
  const std::string request = dir + "/around.json";
  std::ofstream(request) << R"({"type":"path","id":"around","start":[0,0],"goal":[10,0],"robot_radius":0.3,)"
                         << R"("use_map":true,"map":")" << bt << R"(","craters":[]})";
  auto [code, out] = RunCli("query " + request);
  EXPECT_EQ(code, 0) << out;
  PathReplyMsg embedded;
  ASSERT_TRUE(cairn::testing::IsOk(ParsePathReply(out.substr(out.find('{')), &embedded))) << out;  // after OctoMap's stderr line
  ExpectSameReply(embedded, *around);
  // A bad band is refused with the values.
  r.id = "bad-band";
  r.map_z_min = 1.0;
  r.map_z_max = 0.5;
  auto bad = client->Call<PathQuery>(r, 20s);
  ASSERT_TRUE(bad) << bad.message();
  EXPECT_EQ(bad->status, QueryStatus::kInvalidRequest);
  EXPECT_EQ(bad->id, "bad-band");
  EXPECT_NE(bad->message.find("map_z_min must be below map_z_max"), std::string::npos) << bad->message;
}

// kill -9 in the middle of a stream: after a restart the map equals an offline build of every
// sample that reached the log, which includes every acknowledged one.
// A sensor that did not see an acknowledgement publishes the sample again with the same id
// (`cairn play --resend-after`): cairnd acknowledges the repeat with the first sequence number and
// logs and applies it once. The same id from another writer is another sample.
TEST_F(CairndTest, AResentSampleIsAcknowledgedAgainButLoggedOnce) {
  const std::string dir = FreshDataDir("resend");
  StartServer({"--empty", "--data-dir", dir});
  auto a = DdsClient::Create(Config());
  auto b = DdsClient::Create(Config());
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(cairn::testing::IsOk((*a)->WaitForSensorReaders("pointcloud", 1, 10s)));
  ASSERT_TRUE(cairn::testing::IsOk((*b)->WaitForSensorReaders("pointcloud", 1, 10s)));
  const auto stream = MapStream(3);
  const SensorSample& s = stream[0].second;
  ASSERT_EQ(s.kind, SampleKind::kCloud);
  ASSERT_TRUE((*a)->PublishCloud("dup", s.t, s.cloud).ok());
  auto first = (*a)->WaitAck("dup", 15s);
  ASSERT_TRUE(first && first->accepted);
  for (int k = 0; k < 3; ++k) ASSERT_TRUE((*a)->PublishCloud("dup", s.t, s.cloud).ok());  // repeats
  ASSERT_TRUE((*a)->PublishCloud("next", s.t, s.cloud).ok());
  auto next = (*a)->WaitAck("next", 15s);
  ASSERT_TRUE(next && next->accepted);
  EXPECT_EQ(next->seq, first->seq + 1) << "a repeat of \"dup\" was logged";
  ASSERT_TRUE((*b)->PublishCloud("dup", s.t, s.cloud).ok());  // another writer's "dup"
  auto other = (*b)->WaitAck("dup", 15s);
  ASSERT_TRUE(other && other->accepted);
  EXPECT_EQ(other->seq, next->seq + 1);
  server_.Stop(SIGTERM, 10s);
  auto log = ReadSensorLog(dir + "/sensors.cairnlog");
  ASSERT_TRUE(log) << log.message();
  EXPECT_EQ(log->samples.size(), 3u);
}

// Sensor acknowledgements go on the sending client's own topic (cairn/sensors/ack/<its GUID
// prefix>) once cairnd has made it off its listener thread and matched it — on the shared topic
// until then — so one sensor client does not receive every other one's acknowledgements.
TEST_F(CairndTest, SensorAcknowledgementsGoToTheSendersOwnTopic) {
  StartServer({"--empty", "--log-level", "debug"});
  auto a = Client(), b = Client();
  ASSERT_TRUE(cairn::testing::IsOk(a->WaitForSensorReaders("pointcloud", 1, 10s)));
  ASSERT_TRUE(cairn::testing::IsOk(b->WaitForSensorReaders("pointcloud", 1, 10s)));
  const auto stream = MapStream(3);
  const SensorSample& s = stream[0].second;
  ASSERT_EQ(s.kind, SampleKind::kCloud);
  auto topic_of = [&](const std::string& id) {
    const std::string log = server_.output();
    const size_t at = log.find("ack of '" + id + "' written on ");
    if (at == std::string::npos) return std::string();
    const size_t from = at + id.size() + 21;  // past "ack of 'ID' written on "
    return log.substr(from, log.find('\n', from) - from);
  };
  for (DdsClient* client : {a.get(), b.get()}) {
    const std::string who = client == a.get() ? "a" : "b";
    std::string last;
    for (int k = 0; k < 20; ++k) {
      const std::string id = who + std::to_string(k);
      ASSERT_TRUE(client->PublishCloud(id, s.t, s.cloud).ok());
      auto ack = client->WaitAck(id, 15s);
      ASSERT_TRUE(ack && ack->accepted) << id;
      ASSERT_TRUE(server_.WaitForOutput("ack of '" + id + "' written on ", 5s));
      last = topic_of(id);
      if (last.rfind("cairn/sensors/ack/", 0) == 0) break;
      std::this_thread::sleep_for(50ms);
    }
    EXPECT_EQ(last.rfind("cairn/sensors/ack/", 0), 0u) << who << "'s acknowledgements stayed on " << last;
  }
  // A client's first acknowledgement is always on the shared topic: its own is made after it.
  EXPECT_EQ(topic_of("a0"), kSensorAckTopic);
  EXPECT_EQ(topic_of("b0"), kSensorAckTopic);
  // Each client's own topic is its own.
  const std::string log = server_.output();
  std::set<std::string> own_topics;
  for (size_t at = log.find("written on cairn/sensors/ack/"); at != std::string::npos;
       at = log.find("written on cairn/sensors/ack/", at + 1))
    own_topics.insert(log.substr(at + 11, 42));
  EXPECT_EQ(own_topics.size(), 2u);
}

// UDP only (--no-shm, shared_memory = false): Fast DDS 2.9's shared-memory transport can crash a
// surviving peer when the other side dies by kill -9 (eProsima/Fast-DDS#3759, fixed in 2.10);
// this test is about cairnd's log, not about that transport (CI saw one SIGSEGV here).
TEST_F(CairndTest, KillNineMidStreamLosesNoAcknowledgedSample) {
  const std::string dir = FreshDataDir("crash");
  DdsConfig udp = Config();
  udp.shared_memory = false;
  StartServer({"--empty", "--data-dir", dir, "--snapshot-every", "5", "--no-shm"});
  auto created = DdsClient::Create(udp);
  ASSERT_TRUE(created) << created.message();
  std::unique_ptr<DdsClient> sensors = std::move(*created);
  const auto stream = MapStream(40);
  size_t acked = 0;
  for (size_t k = 0; k < 15; ++k) {
    {
    const auto st = Publish(*sensors, stream[k].first, stream[k].second);
    ASSERT_TRUE(st.ok()) << st.message();
  }
    auto ack = sensors->WaitAck(stream[k].first, 15s);
    ASSERT_TRUE(ack && ack->accepted);
    acked = k + 1;
  }
  for (size_t k = 15; k < 40; ++k) ASSERT_TRUE(Publish(*sensors, stream[k].first, stream[k].second).ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  server_.Stop(SIGKILL, 10s);  // mid-stream: the last samples are still on their way
  for (size_t k = 15; k < 40; ++k) {  // acknowledgements that arrived before the kill
    auto ack = sensors->WaitAck(stream[k].first, std::chrono::milliseconds(1));
    if (!ack) break;
    acked = k + 1;
  }
  sensors.reset();
  StartServer({"--empty", "--data-dir", dir, "--snapshot-every", "5", "--no-shm"});
  auto reader = DdsClient::Create(udp);
  ASSERT_TRUE(reader) << reader.message();
  auto map = reader->Map(20s);
  ASSERT_TRUE(map) << map.message();
  EXPECT_GE(map->seq, acked);
  EXPECT_LE(map->seq, 40u);
  // What the start-up line says is what was restored: snapshot and replay together (it used to
  // name the replayed records alone as "samples recovered").
  EXPECT_NE(server_.output().find("restored to seq " + std::to_string(map->seq) + ": "), std::string::npos)
      << server_.output();
  std::printf("killed with %zu acknowledged; %llu samples recovered from snapshot + log\n", acked,
              static_cast<unsigned long long>(map->seq));
  // Offline build of exactly the first `seq` samples of the stream (one publisher: seq = order).
  perception::WorldModel offline(0.1);
  for (size_t k = 0; k < map->seq; ++k) ApplySample(stream[k].second, &offline);
  EXPECT_EQ(map->bytes, offline.BinaryBytes()) << "seq " << map->seq << ", acked " << acked;
}


// Every answer a client can get, for comparing a cairnd before and after a restart.
struct WorldAnswers {
  PathReplyMsg path;
  MapQueryReplyMsg stats, slice, occupancy;
};

WorldAnswers AskEverything(DdsClient& c) {
  WorldAnswers a;
  auto path = c.Call<PathQuery>(Request("p", {0, 0}, {30.48, 30.48}, 2.45), 20s);
  EXPECT_TRUE(path) << path.message();
  if (path) a.path = *path;
  MapQueryRequestMsg q;
  q.id = "m";
  q.kind = "stats";
  if (auto r = c.Call<MapQueryQuery>(q, 20s)) a.stats = *r;
  q.kind = "slice";
  q.min = {-1, -3, 0};
  q.max = {6, 3, 0};
  q.z = 0.5;
  if (auto r = c.Call<MapQueryQuery>(q, 20s)) a.slice = *r;
  q.kind = "occupancy";
  q.point = {3.1, 0, 0.5};
  if (auto r = c.Call<MapQueryQuery>(q, 20s)) a.occupancy = *r;
  return a;
}

void ExpectSameAnswers(const WorldAnswers& before, const WorldAnswers& after, const std::string& update) {
  SCOPED_TRACE("after kill -9 following " + update);
  EXPECT_EQ(before.path.status, QueryStatus::kOk) << before.path.message;
  EXPECT_EQ(after.path.length, before.path.length) << after.path.message;
  EXPECT_EQ(after.path.path, before.path.path);
  EXPECT_EQ(after.stats.stats.craters, before.stats.stats.craters);
  EXPECT_EQ(after.stats.stats.occupied_leaves, before.stats.stats.occupied_leaves);
  EXPECT_EQ(after.stats.stats.leaves, before.stats.stats.leaves);
  EXPECT_EQ(after.slice.grid.data, before.slice.grid.data);
  EXPECT_EQ(after.occupancy.occupancy, before.occupancy.occupancy);
  EXPECT_EQ(after.occupancy.probability, before.occupancy.probability);
}

// What a restart keeps (docs/world_model.md): after each kind of update — a sensor sample, a new
// crater set — cairnd is killed with SIGKILL and restarted on the same data directory, and every
// query answers as before. The crater set used to come back as the bundled 16 for planning (and
// version 1, so an older version was accepted again) while the map kept the published one.
TEST_F(CairndTest, KillNineAfterEachKindOfUpdateChangesNoAnswer) {
  const std::string dir = FreshDataDir("restart_each");
  DdsConfig udp = Config();
  udp.shared_memory = false;
  const std::vector<std::string> args = {"--data-dir", dir, "--no-shm"};
  auto restart = [&](WorldAnswers before, const std::string& update) {
    server_.Stop(SIGKILL, 10s);
    StartServer(args);
    auto client = DdsClient::Create(udp);
    ASSERT_TRUE(client) << client.message();
    ExpectSameAnswers(before, AskEverything(**client), update);
  };
  StartServer(args);
  {
    auto sensors = DdsClient::Create(udp);
    ASSERT_TRUE(sensors) << sensors.message();
    const auto stream = MapStream(4);
    for (const auto& [id, sample] : stream) {
      ASSERT_TRUE(Publish(**sensors, id, sample).ok());
      auto ack = (*sensors)->WaitAck(id, 15s);
      ASSERT_TRUE(ack && ack->accepted) << id;
    }
    restart(AskEverything(**sensors), "sensor samples");
  }
  {
    auto publisher = DdsClient::Create(udp);
    ASSERT_TRUE(publisher) << publisher.message();
    const std::vector<Ring> one = {{{10, 10}, {20, 10}, {20, 20}, {10, 20}}};
    ASSERT_TRUE((*publisher)->PublishCraters("runway", 3, one).ok());
    auto ack = (*publisher)->WaitCraterAck("runway", 3, 20s);
    ASSERT_TRUE(ack && ack->accepted) << (ack ? ack->message : "no acknowledgement");
    const WorldAnswers before = AskEverything(**publisher);
    EXPECT_EQ(before.stats.stats.craters, 1);
    restart(before, "a crater set");
  }
  EXPECT_NE(server_.output().find("crater set version 3 (1 craters) restored"), std::string::npos) << server_.output();
  EXPECT_NE(server_.output().find(", 1 craters"), std::string::npos) << "the ready line names the restored set";
  auto late = DdsClient::Create(udp);
  ASSERT_TRUE(late) << late.message();
  ASSERT_TRUE((*late)->PublishCraters("runway", 2, {}).ok());
  auto refused = (*late)->WaitCraterAck("runway", 2, 20s);
  ASSERT_TRUE(refused);
  EXPECT_FALSE(refused->accepted) << "version 2 after version 3 survived the restart";
  EXPECT_NE(refused->message.find("current 3"), std::string::npos) << refused->message;
}

// A crater set numbered near 2^64 would refuse every later set until a restart: versions may
// step at most kMaxCraterVersionStep past the installed one.
TEST_F(CairndTest, ACraterVersionFarAheadIsRefused) {
  StartServer();
  auto client = Client();
  ASSERT_TRUE(client->PublishCraters("runway", 18446744073709551615ull, {}).ok());
  auto ack = client->WaitCraterAck("runway", 18446744073709551615ull, 20s);
  ASSERT_TRUE(ack);
  EXPECT_FALSE(ack->accepted);
  EXPECT_NE(ack->message.find("jumps more than 1000000"), std::string::npos) << ack->message;
  ASSERT_TRUE(client->PublishCraters("runway", 2, {}).ok());
  auto next = client->WaitCraterAck("runway", 2, 20s);
  ASSERT_TRUE(next);
  EXPECT_TRUE(next->accepted) << next->message;
}

// A slice larger than the wire's old default sequence bound (100,000) arrives whole over DDS,
// equal to the embedded answer on the same map; one past the documented 4e6 cells is refused.
TEST_F(CairndTest, ALargeSliceArrivesWholeOverDds) {
  StartServer({"--empty"});
  auto client = Client();
  MapQueryRequestMsg q;
  q.id = "big";
  q.kind = "slice";
  q.min = {-2, -13, 0};
  q.max = {130, 38, 0};
  q.z = 1;
  auto reply = client->Call<MapQueryQuery>(q, 30s);
  ASSERT_TRUE(reply) << reply.message();
  ASSERT_EQ(reply->status, QueryStatus::kOk) << reply->message;
  EXPECT_EQ(reply->grid.width, 1320);
  EXPECT_EQ(reply->grid.height, 510);
  EXPECT_EQ(reply->grid.data.size(), 673200u);
  q.max = {199, 199, 0};  // 2010 x 2010 at 0.1 m
  q.min = {-2, -2, 0};
  auto refused = client->Call<MapQueryQuery>(q, 30s);
  ASSERT_TRUE(refused) << refused.message();
  EXPECT_EQ(refused->status, QueryStatus::kInvalidRequest);
  EXPECT_NE(refused->message.find("larger than 4000000 cells"), std::string::npos) << refused->message;
}

// A long-lived client keeps working across a cairnd crash and restart without being restarted
// itself (issue "Beyond one machine"): while cairnd is down its calls fail within their timeout
// (an error, not a hang), and after the restart the same DdsClient is answered again — by the new
// process, found by Fast DDS's unicast discovery on the loopback profile. UDP only, as above.
TEST_F(CairndTest, ALongLivedClientIsAnsweredByARestartedCairnd) {
  DdsConfig udp = Config();
  udp.shared_memory = false;
  StartServer({"--no-shm"});
  auto created = DdsClient::Create(udp);
  ASSERT_TRUE(created) << created.message();
  std::unique_ptr<DdsClient> client = std::move(*created);
  PathRequestMsg r = Request("before", {0, 0}, {30.48, 30.48}, 2.45);
  auto before = client->Call<PathQuery>(r, 20s);
  ASSERT_TRUE(before) << before.message();
  ASSERT_EQ(before->status, QueryStatus::kOk) << before->message;
  server_.Stop(SIGKILL, 10s);
  r.id = "down";
  const auto t_down = std::chrono::steady_clock::now();
  auto down = client->Call<PathQuery>(r, 2s);
  EXPECT_FALSE(down) << "answered with no cairnd running";
  EXPECT_LT(std::chrono::steady_clock::now() - t_down, 5s) << "a call without a server must end at its timeout";
  StartServer({"--no-shm"});
  const auto t_up = std::chrono::steady_clock::now();
  r.id = "after";
  auto after = client->Call<PathQuery>(r, 30s);
  const double recovered = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_up).count();
  ASSERT_TRUE(after) << after.message();
  EXPECT_EQ(after->id, "after");
  EXPECT_EQ(after->status, QueryStatus::kOk) << after->message;
  EXPECT_EQ(after->length, before->length);
  std::printf("the same client was answered %.2f s after cairnd was ready again\n", recovered);
}

// ---- "One query, declared once" and "Hostile input" over DDS

// A handler that throws answers INTERNAL_ERROR at once (it used to log and send nothing, so the
// client waited out its timeout); the other queries keep serving.
TEST_F(CairndTest, AThrowingHandlerAnswersInternalErrorAtOnce) {
  StartServer({"--inject-fault", "ginv"});
  auto client = Client();
  ASSERT_TRUE(cairn::testing::IsOk(client->WaitForServer(15s)));
  GinvRequestMsg g;
  g.id = "boom";
  g.matrix = Eigen::MatrixXd::Identity(2, 2);
  const auto t0 = std::chrono::steady_clock::now();
  auto reply = client->Call<GinvQuery>(g, 10s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(reply) << reply.message();
  EXPECT_EQ(reply->status, QueryStatus::kInternalError);
  EXPECT_EQ(reply->id, "boom");
  EXPECT_NE(reply->message.find("injected"), std::string::npos) << reply->message;
  EXPECT_LT(seconds, 1.0);
  auto path = client->Call<PathQuery>(Request("after-fault", {0, 0}, {30.48, 30.48}, 2.45), 15s);
  ASSERT_TRUE(path) << path.message();
  EXPECT_EQ(path->status, QueryStatus::kOk);
}

// Two clients using the same id each get their own answer (replies used to be matched by id
// alone, so one client could receive the other's path).
TEST_F(CairndTest, TwoClientsWithTheSameIdGetTheirOwnAnswers) {
  StartServer();
  auto a = Client(), b = Client();
  ASSERT_TRUE(cairn::testing::IsOk(a->WaitForServer(15s)));
  ASSERT_TRUE(cairn::testing::IsOk(b->WaitForServer(15s)));
  PathRequestMsg ra = Request("x", {0, 0}, {30.48, 30.48}, 2.45);
  PathRequestMsg rb = Request("x", {0, 0}, {10, 0}, 0.5);
  rb.craters = std::vector<Ring>{};  // an empty field: the straight line
  auto solo = a->Call<PathQuery>(ra, 15s);
  ASSERT_TRUE(solo && solo->status == QueryStatus::kOk);
  ASSERT_GT(solo->length, 43.2);  // around the runway's craters: longer than the 43.1 m diagonal
  for (int round = 0; round < 10; ++round) {
    std::optional<Result<PathReplyMsg>> ya, yb;
    std::thread ta([&] { ya = a->Call<PathQuery>(ra, 15s); });
    std::thread tb([&] { yb = b->Call<PathQuery>(rb, 15s); });
    ta.join();
    tb.join();
    ASSERT_TRUE(*ya) << ya->message();
    ASSERT_TRUE(*yb) << yb->message();
    EXPECT_EQ((**ya).length, solo->length) << "round " << round;
    EXPECT_NEAR((**yb).length, 10.0, 1e-9) << "round " << round;
  }
}

// The line of cairnd's debug log that says where reply `id` went: "... reply 'ID' written on
// TOPIC (N readers matched)"; empty if there is none yet.
std::string ReplyLine(const std::string& log, const std::string& id) {
  const size_t at = log.find("reply '" + id + "' written on ");
  if (at == std::string::npos) return "";
  return log.substr(at, log.find('\n', at) - at);
}

// Each client reads a query's replies on a topic of its own (cairn/<query>/reply/<its GUID
// prefix>), so a reply reaches the client that asked and nobody else — not other path clients,
// and not a client of another query (one client's 8 MB workspace maps never pass through another
// that asks for paths: README, the flood benchmark). A client configured for the shared topic
// (as clients were before) is answered there, beside them, after its first reply has waited for
// a reader on its own topic that never comes (500 ms). cairnd's debug log names the topic
// and how many readers each reply reached.
TEST_F(CairndTest, AReplyGoesOnlyToTheClientThatAsked) {
  StartServer({"--log-level", "debug"});
  auto a = Client(), b = Client(), mapper = Client();
  DdsConfig shared_config = Config();
  shared_config.private_reply_topics = false;
  auto shared1 = DdsClient::Create(shared_config), shared2 = DdsClient::Create(shared_config);
  ASSERT_TRUE(shared1 && shared2);
  ASSERT_TRUE(cairn::testing::IsOk(a->WaitForServer(15s)));
  struct Asker {
    DdsClient* client;
    std::string id;
    const char* topic;  // where its reply must go
    int readers;        // and how many readers that topic has then
  };
  // Every client also reads the shared topic (where cairnd answers it if its own topic never
  // matches), so a reply written there reaches all who asked a path query so far: three, then
  // four. What this test shows is that nothing else is written there.
  const Asker askers[] = {{a.get(), "from-a", "cairn/path/reply/", 1},
                          {b.get(), "from-b", "cairn/path/reply/", 1},
                          {(*shared1).get(), "from-shared1", "cairn/path/reply (", 3},
                          {(*shared2).get(), "from-shared2", "cairn/path/reply (", 4},
                          {a.get(), "from-a-again", "cairn/path/reply/", 1}};
  for (const auto& asker : askers) {
    ASSERT_TRUE(cairn::testing::IsOk(asker.client->WaitForServer(15s))) << asker.id;
    auto path = asker.client->Call<PathQuery>(Request(asker.id, {0, 0}, {10, 0}, 0.5), 15s);
    ASSERT_TRUE(path) << asker.id << ": " << path.message();
    EXPECT_EQ(path->status, QueryStatus::kOk) << asker.id;
    EXPECT_EQ(path->id, asker.id);
    ASSERT_TRUE(server_.WaitForOutput("reply '" + asker.id + "' written on ", 5s)) << server_.output();
    const std::string line = ReplyLine(server_.output(), asker.id);
    EXPECT_NE(line.find(asker.topic), std::string::npos) << line;
    EXPECT_NE(line.find("(" + std::to_string(asker.readers) + " readers matched)"), std::string::npos) << line;
  }
  const std::string topic_a = ReplyLine(server_.output(), "from-a");
  const std::string topic_b = ReplyLine(server_.output(), "from-b");
  EXPECT_NE(topic_a.substr(topic_a.find("cairn/")), topic_b.substr(topic_b.find("cairn/"))) << "a and b share a topic";
  WorkspaceMapRequestMsg m;
  ASSERT_TRUE(cairn::testing::IsOk(ParseWorkspaceMapRequest(
      R"({"type":"workspace_map","chain":"rr1207","joints":[1,2],"cells":[20,20],"measure":"condition"})", &m)));
  m.id = "from-mapper";
  auto map = mapper->Call<WorkspaceMapQuery>(m, 15s);
  ASSERT_TRUE(map && map->status == QueryStatus::kOk) << (map ? map->message : map.message());
  ASSERT_TRUE(server_.WaitForOutput("reply 'from-mapper' written on ", 5s)) << server_.output();
  EXPECT_NE(ReplyLine(server_.output(), "from-mapper").find("cairn/workspace_map/reply/"), std::string::npos);
  EXPECT_NE(ReplyLine(server_.output(), "from-mapper").find("(1 readers matched)"), std::string::npos);
  EXPECT_EQ(a->UnexpectedReplies() + b->UnexpectedReplies() + mapper->UnexpectedReplies(), 0u) << server_.output();
}

// cairnd makes a client's reply topic at its first request and retires it once the client has
// gone, so clients that come and go leave no writers behind.
TEST_F(CairndTest, AClientsReplyTopicIsRetiredWhenItLeaves) {
  StartServer({"--log-level", "debug"});
  auto staying = Client();
  ASSERT_TRUE(cairn::testing::IsOk(staying->WaitForServer(15s)));
  // Clients that come, ask once and go, one after another: cairnd's log names each one's topic as
  // it makes it ("path: reply topic cairn/path/reply/HEX made for CLIENT").
  constexpr int kLeaving = 8;
  std::vector<std::string> names;
  for (int c = 0; c < kLeaving; ++c) {
    auto leaving = Client();
    ASSERT_TRUE(cairn::testing::IsOk(leaving->WaitForServer(15s)));
    const std::string id = "before-leaving-" + std::to_string(c);
    auto path = leaving->Call<PathQuery>(Request(id, {0, 0}, {10, 0}, 0.5), 15s);
    ASSERT_TRUE(path && path->status == QueryStatus::kOk) << id;
    ASSERT_TRUE(server_.WaitForOutput("reply '" + id + "' written on ", 5s));
    const std::string log = server_.output();
    size_t made = 0;
    for (int k = 0; k <= c; ++k) made = log.find(" made for ", made + 1);
    ASSERT_NE(made, std::string::npos) << log;
    names.push_back(log.substr(made + 10, log.find('\n', made) - made - 10));
  }
  auto all_retired = [&] {
    const std::string log = server_.output();
    return std::all_of(names.begin(), names.end(),
                       [&](const std::string& n) { return log.find("reply topic of " + n + " retired") != std::string::npos; });
  };
  // The next request after a client's reader is gone sweeps.
  for (int i = 0; i < 20 && !all_retired(); ++i) {
    auto other = staying->Call<PathQuery>(Request("staying-" + std::to_string(i), {0, 0}, {10, 0}, 0.5), 15s);
    ASSERT_TRUE(other && other->status == QueryStatus::kOk);
    std::this_thread::sleep_for(200ms);
  }
  EXPECT_TRUE(all_retired()) << server_.output();
  // The staying client keeps its topic.
  auto after = staying->Call<PathQuery>(Request("after-retiring", {0, 0}, {10, 0}, 0.5), 15s);
  ASSERT_TRUE(after && after->status == QueryStatus::kOk);
  ASSERT_TRUE(server_.WaitForOutput("reply 'after-retiring' written on ", 5s));
  const std::string line = ReplyLine(server_.output(), "after-retiring");
  EXPECT_NE(line.find("cairn/path/reply/"), std::string::npos) << line;
  EXPECT_NE(line.find("(1 readers matched)"), std::string::npos) << line;
}

// The requests that killed cairnd (an FCL assertion, GiNaC's expression swell) get
// INVALID_REQUEST, and cairnd never opens a file a client names.
TEST_F(CairndTest, HostileRequestsAreRefusedAndTheServiceKeepsAnswering) {
  StartServer();
  auto client = Client();
  ASSERT_TRUE(cairn::testing::IsOk(client->WaitForServer(15s)));
  NullSpaceStepRequestMsg n;
  std::string error;
  ASSERT_TRUE(cairn::testing::IsOk(ParseNullSpaceStepRequest(
      R"({"type":"null_space_step","id":"huge","chain":"rr1207","q":[0.3,0.7,-0.2,1.1,0.4,-0.6,0.2],"velocity":[0.05,0,0],"spheres":[{"center":[0.5,0,0.5],"radius":1e300}]})",
      &n)))
      << error;
  auto huge = client->Call<NullSpaceStepQuery>(n, 15s);
  ASSERT_TRUE(huge) << huge.message();
  EXPECT_EQ(huge->status, QueryStatus::kInvalidRequest) << huge->message;
  n.spheres.clear();
  n.id = "fifo";
  n.octree = "/dev/zero";
  auto file = client->Call<NullSpaceStepQuery>(n, 15s);
  ASSERT_TRUE(file) << file.message();
  EXPECT_EQ(file->status, QueryStatus::kInvalidRequest);
  EXPECT_NE(file->message.find("does not open files named by clients"), std::string::npos) << file->message;
  SingularityRequestMsg s;
  std::string dh;
  for (int i = 1; i <= 6; ++i)
    dh += std::string(i > 1 ? "," : "") + R"({"joint":"R","d":"d)" + std::to_string(i) + R"(","a":"a)" + std::to_string(i) +
          R"(","alpha":"al)" + std::to_string(i) + R"("})";
  ASSERT_TRUE(cairn::testing::IsOk(ParseSingularityRequest(R"({"type":"singularity","id":"swell","chain":{"dh":[)" + dh + R"(]},"symbolic":true})",
                                      &s)))
      << error;
  auto swell = client->Call<SingularityQuery>(s, 15s);
  ASSERT_TRUE(swell) << swell.message();
  EXPECT_EQ(swell->status, QueryStatus::kInvalidRequest) << swell->message;
  auto ok = client->Call<PathQuery>(Request("still-here", {0, 0}, {30.48, 30.48}, 2.45), 15s);
  ASSERT_TRUE(ok) << ok.message();
  EXPECT_EQ(ok->status, QueryStatus::kOk);
  EXPECT_GT(server_.pid(), 0);
}

// A request over DDS meets the rules its fields declare, as one read from JSON does (the JSON
// reader checks them as it reads; cairnd checks the message it took off the wire): a path's
// deadline past an hour, an arm plan's frame past 1000.
TEST_F(CairndTest, ARequestOverDdsMeetsItsFieldsDeclaredRules) {
  StartServer();
  auto client = Client();
  ASSERT_TRUE(cairn::testing::IsOk(client->WaitForServer(15s)));
  PathRequestMsg long_wait = Request("long-wait", {0, 0}, {30.48, 30.48}, 2.45);
  long_wait.deadline_ms = 4000000;
  PathRequestMsg parsed;
  EXPECT_FALSE(ParsePathRequest(R"({"type":"path","id":"j","start":[0,0],"goal":[1,1],"robot_radius":1,"deadline_ms":4000000})",
                                &parsed)
                   .ok());
  auto refused = client->Call<PathQuery>(long_wait, 15s);
  ASSERT_TRUE(refused) << refused.message();
  EXPECT_EQ(refused->status, QueryStatus::kInvalidRequest);
  EXPECT_EQ(refused->id, "long-wait");
  EXPECT_NE(refused->message.find("deadline_ms must be a whole number of milliseconds in [1, 3600000], got 4000000"),
            std::string::npos)
      << refused->message;
  long_wait.deadline_ms = 3600000;  // the bound itself is allowed
  long_wait.id = "hour";
  auto hour = client->Call<PathQuery>(long_wait, 15s);
  ASSERT_TRUE(hour) << hour.message();
  EXPECT_EQ(hour->status, QueryStatus::kOk) << hour->message;
}

// The poison pill: 100,000 points 3 km away once killed cairnd after being logged, so every
// restart died too. It is refused before the log; a restart serves every earlier sample.
TEST_F(CairndTest, PoisonPillCloudIsRefusedAndARestartServesEveryEarlierSample) {
  const std::string dir = FreshDataDir("poison");
  StartServer({"--empty", "--data-dir", dir});
  auto client = Client();
  CloudSample wall;
  wall.origin = Eigen::Vector3d(0, 0, 0.5);
  for (double y = -1.5; y <= 1.5; y += 0.1) wall.points.emplace_back(5.02f, float(y), 0.8f);
  {
    const auto st = client->PublishCloud("good", 1.0, wall);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  auto ack = client->WaitAck("good", 15s);
  ASSERT_TRUE(ack && ack->accepted);
  CloudSample pill;
  std::mt19937 rng(15);
  std::uniform_real_distribution<float> u(-100, 100);
  for (int i = 0; i < 100000; ++i) pill.points.emplace_back(3000.f, u(rng), u(rng));
  {
    const auto st = client->PublishCloud("pill", 2.0, pill);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  auto nack = client->WaitAck("pill", 30s);
  ASSERT_TRUE(nack);
  EXPECT_FALSE(nack->accepted);
  EXPECT_NE(nack->message.find("voxels"), std::string::npos) << nack->message;
  auto before = client->Map(20s);
  ASSERT_TRUE(before) << before.message();
  client.reset();
  ASSERT_EQ(server_.Stop(SIGTERM, 10s), 0) << server_.output();
  StartServer({"--empty", "--data-dir", dir});
  auto again = Client();
  auto after = again->Map(20s);
  ASSERT_TRUE(after) << after.message();
  EXPECT_EQ(after->seq, before->seq);
  EXPECT_EQ(after->bytes, before->bytes);
}


// `count` slow workspace maps (`cells` x `cells`) from one client, then, once they are queued,
// one path query from another; returns when each finished.
struct FloodTimes {
  std::vector<std::chrono::steady_clock::time_point> flood_done;
  std::chrono::steady_clock::time_point path_done;
};
FloodTimes FloodThenProbe(DdsClient* flood, DdsClient* other, int count, int cells) {
  WorkspaceMapRequestMsg slow;
  std::string error;
  EXPECT_TRUE(cairn::testing::IsOk(ParseWorkspaceMapRequest(R"({"type":"workspace_map","chain":"rr1207","joints":[1,2],"cells":[)" +
                                           std::to_string(cells) + "," + std::to_string(cells) +
                                           R"(],"measure":"condition"})",
                                       &slow)))
      << error;
  FloodTimes times;
  times.flood_done.resize(count);
  std::vector<std::thread> threads;
  for (int k = 0; k < count; ++k)
    threads.emplace_back([&, k] {
      WorkspaceMapRequestMsg r = slow;
      r.id = "slow-" + std::to_string(k);
      auto reply = flood->Call<WorkspaceMapQuery>(r, 120s);
      EXPECT_TRUE(reply && reply->status == QueryStatus::kOk) << reply.message();
      times.flood_done[k] = std::chrono::steady_clock::now();
    });
  std::this_thread::sleep_for(300ms);  // the flood is queued and running
  auto path = other->Call<PathQuery>(Request("probe", {0, 0}, {30.48, 30.48}, 2.45), 120s);
  times.path_done = std::chrono::steady_clock::now();
  for (auto& t : threads) t.join();
  EXPECT_TRUE(path && path->status == QueryStatus::kOk) << path.message();
  return times;
}

// One client flooding cairnd with slow requests cannot starve another: work is taken round-robin
// per client, so a second client's path query is answered before the flood has drained (with one
// FIFO queue it came after every queued request of the first). An order property, not a timing.
TEST_F(CairndTest, AFloodingClientDoesNotStarveAnother) {
  StartServer({"--workers", "1"});
  auto flood = Client(), other = Client();
  ASSERT_TRUE(cairn::testing::IsOk(flood->WaitForServer(15s)));
  ASSERT_TRUE(cairn::testing::IsOk(other->WaitForServer(15s)));
  // The flood must outlast the probe's 300 ms start: since first replies no longer hold a worker
  // for their client's match (the reply courier), six 60 x 60 maps under the sanitizers were all
  // done before the probe was sent, and the order said nothing.
  const FloodTimes t = FloodThenProbe(flood.get(), other.get(), 6, cairn::testing::kUnderSanitizers ? 150 : 300);
  EXPECT_LT(t.path_done, *std::max_element(t.flood_done.begin(), t.flood_done.end()))
      << "the path query waited for the whole flood";
}

// With two workers, one client's slow requests occupy at most one of them: another client's path
// query starts at once and is answered while the first slow request is still running (with no
// per-client share both workers ran slow requests and the path query waited for one to finish).
TEST_F(CairndTest, OneClientNeverHoldsEveryWorker) {
  StartServer({"--workers", "2"});
  auto flood = Client(), other = Client();
  ASSERT_TRUE(cairn::testing::IsOk(flood->WaitForServer(15s)));
  ASSERT_TRUE(cairn::testing::IsOk(other->WaitForServer(15s)));
  auto warm = other->Call<PathQuery>(Request("warm", {0, 0}, {30.48, 30.48}, 2.45), 60s);  // graph cached
  ASSERT_TRUE(warm && warm->status == QueryStatus::kOk);
  const FloodTimes t = FloodThenProbe(flood.get(), other.get(), 3, cairn::testing::kUnderSanitizers ? 150 : 1000);
  EXPECT_LT(t.path_done, *std::min_element(t.flood_done.begin(), t.flood_done.end()))
      << "the path query waited for a slow request to finish";
}


template <typename Q>
typename Q::Request FromJson(const std::string& text) {
  typename Q::Request r;
  const Status parsed = Q::ParseJson(text, &r);
  EXPECT_TRUE(parsed.ok()) << parsed.message();
  return r;
}

// Heavy work from several clients leaves a worker for light queries: two clients' RRT* arm plans
// (which run to their time limit) and, once they are queued, a path on the prepared graph from a
// third. The path is answered while both plans are still running; with per-client shares alone
// the two plans took both workers and the path waited for one of them (issue "Hostile input,
// second round", item 3: 5 of 11 light requests unanswered within 8 s). An order property.
TEST_F(CairndTest, TwoHeavyClientsLeaveAWorkerForLightQueries) {
  StartServer({"--workers", "2"});
  auto a = Client(), b = Client(), light = Client();
  ASSERT_TRUE(cairn::testing::IsOk(a->WaitForServer(15s)));
  ASSERT_TRUE(cairn::testing::IsOk(b->WaitForServer(15s)));
  ASSERT_TRUE(cairn::testing::IsOk(light->WaitForServer(15s)));
  auto warm = light->Call<PathQuery>(Request("warm", {0, 0}, {30.48, 30.48}, 2.45), 60s);  // graph cached
  ASSERT_TRUE(warm && warm->status == QueryStatus::kOk);
  auto plan = FromJson<ArmPlanQuery>(cairn::testing::DocsExample("arm_plan.json"));
  plan.planner = "RRTstar";
  plan.time_limit = 3;
  std::vector<std::chrono::steady_clock::time_point> heavy_done(2);
  std::vector<std::thread> heavy;
  DdsClient* clients[] = {a.get(), b.get()};
  for (int k = 0; k < 2; ++k)
    heavy.emplace_back([&, k] {
      auto r = plan;
      r.id = "heavy-" + std::to_string(k);
      auto reply = clients[k]->Call<ArmPlanQuery>(r, 60s);
      EXPECT_TRUE(reply) << reply.message();
      heavy_done[k] = std::chrono::steady_clock::now();
    });
  std::this_thread::sleep_for(500ms);  // both plans are queued; one runs
  auto path = light->Call<PathQuery>(Request("light", {0, 0}, {30.48, 30.48}, 2.45), 60s);
  const auto path_done = std::chrono::steady_clock::now();
  for (auto& t : heavy) t.join();
  ASSERT_TRUE(path && path->status == QueryStatus::kOk) << path.message();
  EXPECT_LT(path_done, *std::min_element(heavy_done.begin(), heavy_done.end()))
      << "the light path waited for a heavy plan to finish";
}

// The Dubins request of the hostile-input issue (item 1): a turning radius of 1e-300 m, inside
// the documented (0, 1e6), made each curve check take forever while holding OMPL; every later
// planning request waited on it and SIGTERM could not stop cairnd. It is refused at once, naming
// the least radius for the problem's extent, and the next client's arm plan is answered.
TEST_F(CairndTest, ATinyTurningRadiusIsRefusedAtOnceAndPlanningGoesOn) {
  StartServer();
  auto client = Client(), other = Client();
  ASSERT_TRUE(cairn::testing::IsOk(client->WaitForServer(15s)));
  ASSERT_TRUE(cairn::testing::IsOk(other->WaitForServer(15s)));
  for (const char* radius : {"1e-300", "1e-9"}) {
    auto r = FromJson<PathQuery>(std::string(R"({"type":"path","start":[0,0],"goal":[30,0],"robot_radius":1,)") +
                                 R"("craters":[[[10,-5],[20,-5],[20,5],[10,5]]],"planner":"RRTConnect",)" +
                                 R"("time_limit":0.1,"seed":7,"state_space":"dubins","turning_radius":)" + radius +
                                 R"(,"deadline_ms":2000})");
    const auto t0 = std::chrono::steady_clock::now();
    auto reply = client->Call<PathQuery>(r, 30s);
    ASSERT_TRUE(reply) << reply.message();
    EXPECT_EQ(reply->status, QueryStatus::kInvalidRequest) << reply->message;
    EXPECT_NE(reply->message.find(" m is below 0.0001 of the problem's extent"), std::string::npos) << reply->message;
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 10s);
  }
  auto plan = other->Call<ArmPlanQuery>(FromJson<ArmPlanQuery>(cairn::testing::DocsExample("arm_plan.json")), 30s);
  ASSERT_TRUE(plan) << plan.message();
  EXPECT_EQ(plan->status, QueryStatus::kOk) << plan->message;
}

// A computation that ignores its deadline (--inject-stall: 60 s, a stand-in for a library loop
// a request's parameters make endless) no longer costs the pool a worker for good: once it is
// past its deadline by the margin, its request is answered TIMEOUT and a fresh worker takes its
// place, so the next request — on a one-worker cairnd — is answered.
TEST_F(CairndTest, AJobPastItsDeadlineIsAbandonedAndItsWorkerReplaced) {
  StartServer({"--workers", "1", "--deadline-ms", "500", "--inject-stall", "ginv"});
  auto client = Client();
  ASSERT_TRUE(cairn::testing::IsOk(client->WaitForServer(15s)));
  const auto t0 = std::chrono::steady_clock::now();
  auto stuck = client->Call<GinvQuery>(FromJson<GinvQuery>(cairn::testing::DocsExample("ginv.json")), 20s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(stuck) << stuck.message();
  EXPECT_EQ(stuck->status, QueryStatus::kTimeout) << stuck->message;
  EXPECT_NE(stuck->message.find("its worker was replaced"), std::string::npos) << stuck->message;
  EXPECT_LT(seconds, cairn::testing::kUnderSanitizers ? 10.0 : 4.0);  // 0.5 s deadline + 1.25 s margin
  PathRequestMsg next = Request("after", {0, 0}, {30.48, 30.48}, 2.45);
  next.deadline_ms = 60000;
  auto answered = client->Call<PathQuery>(next, 60s);
  ASSERT_TRUE(answered) << answered.message();
  EXPECT_EQ(answered->status, QueryStatus::kOk) << answered->message;
  EXPECT_NE(server_.output().find("its worker replaced (1 abandoned so far)"), std::string::npos) << server_.output();
}

// SIGTERM stops cairnd within 2 s whatever its workers are doing: a handler stalled for 60 s
// (--inject-stall, a stand-in for a library loop that checks no deadline) used to keep it alive.
TEST_F(CairndTest, SigtermStopsCairndWithinTwoSecondsWhileAWorkerIsStuck) {
  StartServer({"--inject-stall", "ginv"});
  auto client = Client();
  ASSERT_TRUE(cairn::testing::IsOk(client->WaitForServer(15s)));
  auto stuck = client->Call<GinvQuery>(FromJson<GinvQuery>(cairn::testing::DocsExample("ginv.json")), 1s);
  EXPECT_FALSE(stuck) << "a stalled handler answered";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(server_.Stop(SIGTERM, 10s), 0) << server_.output();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 3.0) << server_.output();
  EXPECT_NE(server_.output().find("a worker was still busy"), std::string::npos) << server_.output();
}

// A path whose graph would take far longer than the server's --deadline-ms answers TIMEOUT soon
// after the deadline (the first CGAL union of a large input is not interruptible: about 1 s here),
// frees its worker, caches nothing, and a request giving its own deadline_ms is served normally.
TEST_F(CairndTest, APathPastItsDeadlineAnswersTimeoutAndFreesTheWorker) {
  StartServer({"--workers", "1", "--deadline-ms", "300"});
  auto client = Client();
  ASSERT_TRUE(cairn::testing::IsOk(client->WaitForServer(15s)));
  PathRequestMsg heavy = Request("heavy", {-5, -5}, {1005, 1005}, 0.3);
  heavy.craters = cairn::testing::RandomCraterField(16, 3000, 1000.0, 1.0, 4.0);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto late = client->Call<PathQuery>(heavy, 60s);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_TRUE(late) << late.message();
  EXPECT_EQ(late->status, QueryStatus::kTimeout) << late->message;
  EXPECT_EQ(late->id, "heavy");
  EXPECT_NE(late->message.find("deadline"), std::string::npos) << late->message;
  EXPECT_LT(seconds, cairn::testing::kUnderSanitizers ? 30.0 : 8.0);
  PathRequestMsg ok = Request("runway", {0, 0}, {30.48, 30.48}, 2.45);
  ok.deadline_ms = 60000;  // the runway graph's first build may take longer than 300 ms
  auto served = client->Call<PathQuery>(ok, 60s);
  ASSERT_TRUE(served) << served.message();
  EXPECT_EQ(served->status, QueryStatus::kOk) << served->message;
  EXPECT_GT(served->length, 43.2);
}

// A new crater set is prepared off the query path: after it is installed, cairnd builds the graph
// for the robot radius queries used before, so a query whose deadline is far shorter than that
// build is answered from the prepared graph (without the background build every such query
// would answer TIMEOUT, each rebuilding from scratch), and the answer is the embedded one.
TEST_F(CairndTest, ANewCraterSetIsPreparedOffTheQueryPath) {
  StartServer({"--empty", "--deadline-ms", "60000"});
  auto client = Client();
  ASSERT_TRUE(cairn::testing::IsOk(client->WaitForServer(15s)));
  PathRequestMsg probe = Request("probe", {-5, -5}, {505, 505}, 0.7);
  probe.deadline_ms = 60000;
  auto first = client->Call<PathQuery>(probe, 60s);  // the empty world: records radius 0.7 as used
  ASSERT_TRUE(first && first->status == QueryStatus::kOk) << first.message();
  const auto craters = cairn::testing::RandomCraterField(17, 1200, 500.0, 1.0, 5.0);
  {
    const auto st = client->PublishCraters("runway", 2, craters);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  ASSERT_TRUE(server_.WaitForOutput("crater set version 2 installed", 30s)) << server_.output();
  World embedded;
  ASSERT_TRUE(embedded.SetCraters(craters, 2).ok());
  const auto t0 = std::chrono::steady_clock::now();
  const PathReplyMsg expected = HandlePath(probe, embedded);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(expected.status, QueryStatus::kOk) << expected.message;
  ASSERT_GT(build_s, 0.2) << "the field must take longer to prepare than the short deadline below";
  probe.deadline_ms = 100;
  std::optional<Result<PathReplyMsg>> quick;
  for (int attempt = 0; attempt < 300; ++attempt) {  // the background build: at most 60 s
    quick = client->Call<PathQuery>(probe, 15s);
    ASSERT_TRUE(*quick) << quick->message();
    if ((**quick).status != QueryStatus::kTimeout) break;
    std::this_thread::sleep_for(200ms);
  }
  ASSERT_EQ((**quick).status, QueryStatus::kOk) << (**quick).message;
  ExpectSameReply(**quick, expected);
}


// Planner benchmarks, item 3 over DDS: a seeded OMPL planner that stops at its first solution
// gives cairnd's client exactly the embedded path; the reply names the planner.
TEST_F(CairndTest, ASeededOmplPathOverDdsEqualsTheEmbeddedOne) {
  StartServer();
  auto client = Client();
  PathRequestMsg r = Request("rrt-connect", {0, 0}, {30.48, 30.48}, 2.45);
  r.planner = "RRTConnect";
  r.time_limit = 5;
  r.seed = 42;
  auto runway = LoadRunway(DefaultRunwayDir());
  ASSERT_TRUE(runway) << runway.message();
  World embedded_world;
  ASSERT_TRUE(embedded_world.SetCraters(runway->craters, 1).ok());
  const PathReplyMsg embedded = HandlePath(r, embedded_world);
  ASSERT_EQ(embedded.status, QueryStatus::kOk) << embedded.message;
  auto remote = client->Call<PathQuery>(r, 30s);
  ASSERT_TRUE(remote) << remote.message();
  ASSERT_EQ(remote->status, QueryStatus::kOk) << remote->message;
  EXPECT_EQ(remote->planner, "RRTConnect");
  EXPECT_GT(remote->planning_time, 0.0);
  EXPECT_EQ(remote->path, embedded.path);
  EXPECT_EQ(remote->length, embedded.length);
  const PathReplyMsg exact = HandlePath(Request("exact", {0, 0}, {30.48, 30.48}, 2.45), embedded_world);
  EXPECT_GE(remote->length, exact.length - 1e-9);
  // A Dubins path too: same fields over DDS, same seeded answer.
  r.id = "dubins";
  r.state_space = "dubins";
  r.turning_radius = 2.78;
  r.goal_yaw = M_PI / 4;
  const PathReplyMsg embedded_dubins = HandlePath(r, embedded_world);
  ASSERT_EQ(embedded_dubins.status, QueryStatus::kOk) << embedded_dubins.message;
  auto remote_dubins = client->Call<PathQuery>(r, 30s);
  ASSERT_TRUE(remote_dubins) << remote_dubins.message();
  EXPECT_EQ(remote_dubins->path, embedded_dubins.path);
  EXPECT_EQ(remote_dubins->length, embedded_dubins.length);
  EXPECT_GE(remote_dubins->length, exact.length - 1e-9);
}

// ---- "Planner benchmarks": arm_plan

// A planar 3R arm (0.5, 0.4, 0.3 m, capsules 5 cm) in the x-y plane.
constexpr const char* kPlanarArm = R"("chain": {"dh": [{"joint": "R", "a": 0.5}, {"joint": "R", "a": 0.4},
    {"joint": "R", "a": 0.3}], "capsules": [0.05, 0.05, 0.05]})";

ArmPlanRequestMsg ArmPlan(const std::string& json_fields) {
  ArmPlanRequestMsg r;
  const std::string text = std::string(R"({"type": "arm_plan", )") + kPlanarArm + ", " + json_fields + "}";
  EXPECT_TRUE(cairn::testing::IsOk(ParseArmPlanRequest(text, &r))) << text;
  return r;
}

// The replies as JSON without planning_time (the one field that is a measurement).
std::string WithoutTime(const ArmPlanReplyMsg& reply) {
  ArmPlanReplyMsg r = reply;
  r.planning_time = 0;
  return ArmPlanReplyToJson(r);
}

// arm_plan over DDS: around spheres and around a wall of the live map's voxels (published as a
// point cloud), each reply equal to the embedded one for the same seed (the live map's embedded
// twin is the served map's .bt), every re-checked state clear of the voxels by the test's own
// point-box distance, and a goal inside the wall refused as GOAL_IN_COLLISION.
TEST_F(CairndTest, ArmPlansOverDdsEqualTheEmbeddedOnesAndKeepClearOfTheLiveMap) {
  const std::string dir = FreshDataDir("armplan");
  StartServer({"--empty", "--data-dir", dir});
  auto client = Client();
  ArmPlanRequestMsg spheres = ArmPlan(R"("id": "spheres", "q_start": [0, 0, 0], "q_goal": [1.5707963267948966, 0, 0],
      "spheres": [{"center": [0.75, 0.75, 0], "radius": 0.15}], "clearance": 0.02, "seed": 7, "time_limit": 5)");
  const ArmPlanReplyMsg embedded = Answer<ArmPlanQuery>(spheres, QueryContext{});
  ASSERT_EQ(embedded.status, QueryStatus::kOk) << embedded.message;
  auto remote = client->Call<ArmPlanQuery>(spheres, 30s);
  ASSERT_TRUE(remote) << remote.message();
  EXPECT_EQ(remote->id, "spheres");
  EXPECT_EQ(remote->planner, "RRTConnect");
  EXPECT_GT(remote->planning_time, 0.0);
  EXPECT_EQ(WithoutTime(*remote), WithoutTime(embedded));

  // A wall on the 45-degree line from r = 0.75 m to 1.45 m, 20 cm high around the arm's plane.
  CloudSample wall;
  wall.origin = Eigen::Vector3d(0, 0, 1.0);
  for (double r = 0.75; r <= 1.45; r += 0.02)
    for (double z = -0.1; z <= 0.1; z += 0.02) wall.points.emplace_back(float(r * M_SQRT1_2), float(r * M_SQRT1_2), float(z));
  ASSERT_TRUE(client->PublishCloud("wall", 1.0, wall).ok());
  auto ack = client->WaitAck("wall", 15s);
  ASSERT_TRUE(ack && ack->accepted);
  ArmPlanRequestMsg around = ArmPlan(R"("id": "around", "q_start": [0.2, 0, 0], "q_goal": [1.3, 0, 0],
      "use_map": true, "clearance": 0.01, "seed": 3, "time_limit": 10)");
  auto live = client->Call<ArmPlanQuery>(around, 60s);
  ASSERT_TRUE(live) << live.message();
  ASSERT_EQ(live->status, QueryStatus::kOk) << live->message;
  // Every arm point crosses the wall's line inside r ~ 0.65 m, so joint 2 folds by more than about
  // 80 degrees and back: well over 2.5 rad of joint-space length, where the free sweep needs 1.1.
  EXPECT_GT(live->length, 2.5);
  const std::string bt = dir + "/served.bt";
  auto served = ServedMap(*client, bt);
  ASSERT_TRUE(served) << served.message();
  std::vector<std::pair<Eigen::Vector3d, double>> voxels;
  for (const auto& leaf : served->OccupiedLeaves())
    if (std::abs(leaf.first.z()) < 0.5) voxels.push_back(leaf);
  ASSERT_GT(voxels.size(), 10u);
  geometry::SerialChain arm;
  for (double a : {0.5, 0.4, 0.3}) arm.joints.push_back({geometry::JointType::kRevolute, 0, 0, a, 0});
  double worst = INFINITY;
  for (int i = 1; i < live->waypoints.rows(); ++i) {
    const Eigen::VectorXd a = live->waypoints.row(i - 1).transpose(), b = live->waypoints.row(i).transpose();
    const int steps = std::max(2, static_cast<int>(std::ceil((b - a).lpNorm<Eigen::Infinity>() * 2.2 / 0.005)));
    for (int s = 0; s <= steps; ++s) {
      const auto X = geometry::FramePoses(arm, a + (b - a) * (double(s) / steps));
      for (int link = 1; link <= 3; ++link)
        for (int k = 0; k <= 100; ++k) {
          const Eigen::Vector3d p = X[link - 1].translation() + (X[link].translation() - X[link - 1].translation()) * (k / 100.0);
          for (const auto& [c, size] : voxels)
            worst = std::min(worst, ((p - c).cwiseAbs() - Eigen::Vector3d::Constant(size / 2)).cwiseMax(0.0).norm() - 0.05);
        }
    }
  }
  EXPECT_GE(worst, 0.01 - 0.005) << "5 mm of slack for the test's 1/100-link sampling";
  // Embedded on the served map file: the same plan.
  ArmPlanRequestMsg from_file = around;
  from_file.use_map = false;
  from_file.map = bt;
  EXPECT_EQ(WithoutTime(Answer<ArmPlanQuery>(from_file, QueryContext{})), WithoutTime(*live));
  // cairnd never opens a client's path.
  from_file.id = "path";
  auto refused = client->Call<ArmPlanQuery>(from_file, 20s);
  ASSERT_TRUE(refused) << refused.message();
  EXPECT_EQ(refused->status, QueryStatus::kInvalidRequest);
  EXPECT_NE(refused->message.find("map:"), std::string::npos) << refused->message;
  // A goal with the tool inside the wall.
  ArmPlanRequestMsg blocked = around;
  blocked.id = "blocked";
  blocked.q_goal = Eigen::Vector3d(M_PI / 4, 0, 0);
  auto goal = client->Call<ArmPlanQuery>(blocked, 20s);
  ASSERT_TRUE(goal) << goal.message();
  EXPECT_EQ(goal->id, "blocked");
  EXPECT_EQ(goal->status, QueryStatus::kGoalInCollision) << goal->message;
  EXPECT_EQ(goal->waypoints.size(), 0);
}

// ---- "The logs robots already have": cairn play RUN.bag

void CairndTest::ExpectPlayedBagGivesBuildMapsMap(const std::string& name, const std::string& bag,
                                                  nlohmann::json* report) {
  const std::string dir = FreshDataDir(name);
  const std::string bags = dir + "_bags";
  std::filesystem::create_directories(bags);
  ASSERT_EQ(std::system(("/usr/bin/python3 " + std::string(CAIRN_SOURCE_DIR) + "/tests/bags/write_ros1_bags.py " +
                         bags + " > /dev/null 2>&1").c_str()),
            0)
      << "python3-rosbag";
  StartServer({"--empty", "--data-dir", dir});
  auto [code, out] = RunCli("play " + bags + "/" + bag + " --rate 0 --domain " + std::to_string(TestDomain()), true);
  ASSERT_EQ(code, 0) << out;
  *report = nlohmann::json::parse(out);
  auto [built_code, built] = RunCli("build-map " + bags + "/" + bag + " --out " + bags + "/offline.bt --quiet", true);
  ASSERT_EQ(built_code, 0) << built;
  std::ifstream in(bags + "/offline.bt", std::ios::binary);
  const std::string offline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto map = Client()->Map(20s);
  ASSERT_TRUE(map) << map.message();
  EXPECT_EQ(map->bytes.size(), offline.size());
  EXPECT_TRUE(map->bytes == offline) << "the served map differs from build-map's";
  // ... and `cairn map-save` (octomap_saver's job) writes that map as a .bt file.
  auto [save_code, saved] = RunCli("map-save " + bags + "/saved.bt --domain " + std::to_string(TestDomain()), true);
  ASSERT_EQ(save_code, 0) << saved;
  EXPECT_EQ(nlohmann::json::parse(saved)["bytes"], offline.size()) << saved;
  EXPECT_TRUE(cairn::testing::ReadFileBytes(bags + "/saved.bt") == offline) << "map-save's file differs from build-map's";
  std::filesystem::remove_all(bags);
}

// A ROS 1 bag written by ROS's own writer (python3-rosbag), played into a fresh cairnd, gives the
// map `cairn build-map` makes of the same bag, byte for byte.
TEST_F(CairndTest, PlayingARos1BagGivesTheMapOfBuildMap) {
  nlohmann::json report;
  ExpectPlayedBagGivesBuildMapsMap("play_bag", "scans.bag", &report);
  EXPECT_EQ(report["samples"], 21);
  EXPECT_EQ(report["acknowledged"], 21);
}

// sensor_msgs/Range readings played as ultrasonic samples: the served map is build-map's.
TEST_F(CairndTest, PlayingRangeReadingsGivesTheMapOfBuildMap) {
  nlohmann::json report;
  ExpectPlayedBagGivesBuildMapsMap("play_ranges", "ranges.bag", &report);
  EXPECT_EQ(report["acknowledged"], 2) << report;
}

// ---- "Hostile input, second round", item 5: a log whose sensor stamps mix clocks

// Written to a .cairnlog with `t` replacing each sample's stamp (a crater set where `t` is NaN).
std::string WriteStampedLog(const std::string& path, const std::vector<double>& stamps) {
  std::filesystem::remove(path);
  auto w = SensorLogWriter::Open(path);
  if (!w) return w.message();
  auto stream = MapStream(static_cast<int>(stamps.size()));
  for (size_t i = 0; i < stamps.size(); ++i) {
    SensorSample s = stream[i].second;
    s.seq = i + 1;
    s.t = stamps[i];
    if (std::isnan(stamps[i])) {
      s = SensorSample{};
      s.seq = i + 1;
      s.t = 1.8e9;  // cairnd's wall clock, as its data-dir log writes crater sets
      s.kind = SampleKind::kCraters;
      s.craters.craters = {{{10, 10}, {11, 10}, {11, 11}, {10, 11}}};
      s.craters.version = 1;
    }
    if (auto st = w->Append(s, false); !st.ok()) return st.message();
  }
  return "";
}

// At --rate 1, a sensor sample at a wall-clock stamp after others at 0-1 s would be waited for
// 57 years: it is refused before anything is sent, naming both samples (no cairnd runs here; a
// log that passed would fail later with "no cairnd is reading"). A crater set's wall-clock stamp
// is not paced, and --rate 0 waits for nothing: both get past the check.
TEST_F(CairndTest, PlayRefusesSensorStampsOfTwoClocks) {
  const std::string dir = FreshDataDir("play_clocks");
  std::filesystem::create_directories(dir);
  const std::string mixed = dir + "/mixed.cairnlog", craters = dir + "/craters.cairnlog";
  ASSERT_EQ(WriteStampedLog(mixed, {0, 0.5, 1.8e9, 1.5}), "");
  ASSERT_EQ(WriteStampedLog(craters, {0, std::nan(""), 0.5, 1}), "");
  const std::string args = " --ack-timeout 0.5 --domain " + std::to_string(TestDomain());
  auto [code, out] = RunCli("play " + mixed + args);
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("sample 3 (pointcloud, t = 1800000000 s)"), std::string::npos) << out;
  EXPECT_NE(out.find("from sample 2"), std::string::npos) << out;
  EXPECT_NE(out.find("not one clock"), std::string::npos) << out;
  for (const std::string& passes : {"play " + mixed + " --rate 0", "play " + craters}) {
    auto [c, o] = RunCli(passes + args);
    EXPECT_EQ(c, 1) << passes << ": " << o;
    EXPECT_NE(o.find("no cairnd is reading"), std::string::npos) << passes << ": " << o;
  }
  std::filesystem::remove_all(dir);
}

// ---- "First contact": cairn play

// The demo's sensor log played into a fresh cairnd gives the map of an offline build of the same
// log (bytes, and the stats a user asks for: resolution, crater count); a sample cairnd refuses is
// counted and turns the exit code to 3.
TEST_F(CairndTest, PlayingTheDemoLogGivesTheOfflineMap) {
  const std::string dir = FreshDataDir("play");
  StartServer({"--empty", "--data-dir", dir});
  const std::string log = std::string(CAIRN_SOURCE_DIR) + "/data/world/sensors.cairnlog";
  auto [code, out] =
      RunCli("play " + log + " --rate 0 --domain " + std::to_string(TestDomain()), /*stdout_only=*/true);
  ASSERT_EQ(code, 0) << out;
  const auto report = nlohmann::json::parse(out);
  perception::WorldModel offline(0.1);
  std::string error;
  const auto built = BuildMapFromLog(log, &offline, nullptr);
  ASSERT_TRUE(built) << built.message();
  EXPECT_EQ(report["samples"], built->applied);
  EXPECT_EQ(report["acknowledged"], built->applied);
  EXPECT_EQ(report["rejected"], 0);
  EXPECT_EQ(report["crater_sets"], 1);
  auto client = Client();
  MapQueryRequestMsg stats;
  stats.id = "stats";
  stats.kind = "stats";
  auto served = client->Call<MapQueryQuery>(stats, 20s);
  ASSERT_TRUE(served) << served.message();
  ASSERT_EQ(served->status, QueryStatus::kOk) << served->message;
  const auto expected = offline.Stats();
  EXPECT_EQ(served->stats.resolution, 0.1);
  EXPECT_EQ(served->stats.craters, expected.craters);
  EXPECT_GT(expected.craters, 0);
  EXPECT_EQ(served->stats.occupied_leaves, expected.occupied_leaves);
  EXPECT_EQ(served->stats.free_leaves, expected.free_leaves);
  EXPECT_EQ(served->seq, static_cast<uint64_t>(built->applied));
  auto map = client->Map(20s);
  ASSERT_TRUE(map) << map.message();
  EXPECT_EQ(map->bytes, offline.BinaryBytes());

  // A log with a sample cairnd refuses (a NaN sonar range, written past validation).
  const std::string bad = dir + "_bad.cairnlog";
  std::filesystem::remove(bad);
  {
    auto w = SensorLogWriter::Open(bad);
    ASSERT_TRUE(w) << w.message();
    auto stream = MapStream(5);
    uint64_t seq = 0;
    for (auto& [id, s] : stream) {
      s.seq = ++seq;
      if (seq == 3) {
        s.kind = SampleKind::kSonar;
        s.sonar.reading.range = std::numeric_limits<double>::quiet_NaN();
      }
      {
    const auto st = w->Append(s, false);
    ASSERT_TRUE(st.ok()) << st.message();
  }
    }
  }
  auto [code2, out2] = RunCli("play " + bad + " --rate 0 --domain " + std::to_string(TestDomain()), true);
  EXPECT_EQ(code2, 3) << out2;
  const auto report2 = nlohmann::json::parse(out2);
  EXPECT_EQ(report2["acknowledged"], 4);
  EXPECT_EQ(report2["rejected"], 1);
  EXPECT_NE(report2["first_rejection"].get<std::string>().find("sample 3"), std::string::npos) << out2;
  // Offline, the skipped record is named with its reason (it used to say "1 records skipped
  // (invalid under today's limits)"), and a log none of whose records apply is an error.
  auto [code_b, out_b] = RunCli("build-map " + bad + " --out " + dir + "_bad.bt", true);
  EXPECT_EQ(code_b, 0) << out_b;
  const auto built_bad = nlohmann::json::parse(out_b);
  ASSERT_EQ(built_bad["skipped_records"].size(), 1u) << out_b;
  EXPECT_EQ(built_bad["skipped_records"][0]["seq"], 3);
  EXPECT_FALSE(built_bad["skipped_records"][0]["reason"].get<std::string>().empty()) << out_b;
  const std::string all_bad = dir + "_all_bad.cairnlog";
  std::filesystem::remove(all_bad);
  {
    auto w = SensorLogWriter::Open(all_bad);
    ASSERT_TRUE(w) << w.message();
    SensorSample nan_sonar;
    nan_sonar.kind = SampleKind::kSonar;
    nan_sonar.seq = 1;
    nan_sonar.sonar.reading.range = std::numeric_limits<double>::quiet_NaN();
    ASSERT_TRUE(w->Append(nan_sonar, false).ok());
  }
  auto [code_a, out_a] = RunCli("build-map " + all_bad + " --out " + dir + "_all_bad.bt");
  EXPECT_EQ(code_a, 1) << out_a;
  EXPECT_NE(out_a.find("no record could be applied (1 skipped; first: record seq 1: "), std::string::npos) << out_a;
  // No cairnd on the domain: a clear error, not a hang.
  auto [code3, out3] = RunCli("play " + bad + " --ack-timeout 1 --domain " + std::to_string(TestDomain() + 1));
  EXPECT_EQ(code3, 1) << out3;
  EXPECT_NE(out3.find("no cairnd is reading"), std::string::npos) << out3;
}

// `cairn world publish` used to print "published", rc 0, when cairnd rejected the set, when no
// cairnd ran, and when the version was not newer. It now waits for cairnd's answer.
TEST_F(CairndTest, WorldPublishReportsAcceptedRejectedAndNoServer) {
  StartServer();
  const std::string dir = FreshDataDir("publish");
  std::filesystem::create_directories(dir);
  const std::string good = dir + "/good.json", bad = dir + "/bad.json";
  std::ofstream(good) << R"({"craters": [[[1, 1], [3, 1], [3, 3], [1, 3]], [[10, 10], [12, 10], [11, 12]]]})";
  std::ofstream(bad) << R"({"craters": [[[0, 0], [2, 2], [2, 0], [0, 2]]]})";  // a bow tie
  const std::string domain = " --domain " + std::to_string(TestDomain());
  auto [c1, o1] = RunCli("world publish " + good + " --version 5" + domain, true);
  EXPECT_EQ(c1, 0) << o1;
  auto r1 = nlohmann::json::parse(o1);
  EXPECT_EQ(r1["status"], "accepted") << o1;
  EXPECT_EQ(r1["exit_code"], 0) << o1;
  // The first acknowledgement, or (when cairnd's acknowledgement writer had not matched this
  // client's reader yet, and the answer to the resend is the one read) that of the repeat.
  const std::string said = r1["message"];
  EXPECT_TRUE(said.find("installed 2 craters as version 5") != std::string::npos || said == "version 5 is installed")
      << o1;
  // The installed set is what cairnd now serves, and it is in the world map's crater layer.
  auto client = Client();
  auto served = client->WaitCraters(5, 15s);
  ASSERT_TRUE(served);
  EXPECT_EQ(served->size(), 2u);
  MapQueryRequestMsg stats;
  stats.id = "stats";
  stats.kind = "stats";
  auto s = client->Call<MapQueryQuery>(stats, 15s);
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(s->stats.craters, 2);
  // The installed version again: the same set is acknowledged, another set under it is refused.
  auto [c5, o5] = RunCli("world publish " + good + " --version 5" + domain, true);
  EXPECT_EQ(c5, 0) << o5;
  EXPECT_NE(o5.find("version 5 is installed"), std::string::npos) << o5;
  const std::string other = dir + "/other.json";
  std::ofstream(other) << R"({"craters": [[[30, 30], [33, 30], [33, 33], [30, 33]]]})";
  auto [c6, o6] = RunCli("world publish " + other + " --version 5" + domain, true);
  EXPECT_EQ(c6, 3) << o6;
  EXPECT_NE(o6.find("is installed with another crater set"), std::string::npos) << o6;
  // Not newer; not simple: refused with cairnd's reason, exit 3, the old set kept.
  auto [c2, o2] = RunCli("world publish " + good + " --version 4" + domain, true);
  EXPECT_EQ(c2, 3) << o2;
  EXPECT_NE(o2.find("versions must increase (current 5)"), std::string::npos) << o2;
  auto [c3, o3] = RunCli("world publish " + bad + " --version 6" + domain, true);
  EXPECT_EQ(c3, 3) << o3;
  EXPECT_NE(o3.find("\"rejected\""), std::string::npos) << o3;
  EXPECT_NE(o3.find("self-intersect"), std::string::npos) << o3;
  auto kept = client->Call<MapQueryQuery>(stats, 15s);  // (the topic itself also carries the refused sets)
  ASSERT_TRUE(kept) << kept.message();
  EXPECT_EQ(kept->stats.craters, 2);
  EXPECT_EQ(kept->seq, s->seq);
  // Nobody on the domain: exit 4, said so. A domain free now (not TestDomain() + 1: a test running
  // beside this one may have picked that as its own, and its cairnd answered).
  const int nobody = cairn::testing::FreeDomain();
  ASSERT_GE(nobody, 0);
  auto [c4, o4] = RunCli("world publish " + good + " --version 7 --timeout 1 --domain " + std::to_string(nobody), true);
  EXPECT_EQ(c4, 4) << o4;
  EXPECT_NE(o4.find("no_server"), std::string::npos) << o4;
}

// `cairn query --lines`: one request per line, one reply per line in order (garbage and unknown
// types answered in place, blank lines skipped), embedded and through one cairnd participant, the
// same replies both ways; several files answered in order. Exit code: the worst answer's.
TEST_F(CairndTest, QueryLinesAnswersOneReplyPerRequestInOrder) {
  StartServer();
  const std::string dir = FreshDataDir("lines");
  std::filesystem::create_directories(dir);
  const std::string ex = std::string(CAIRN_SOURCE_DIR) + "/docs/examples/";
  auto compact = [&](const std::string& name) {
    std::ifstream in(ex + name);
    return nlohmann::json::parse(in).dump();
  };
  const std::string lines = dir + "/requests.jsonl";
  {
    std::ofstream out(lines);
    out << compact("path.json") << "\n"
        << compact("ginv.json") << "\n"
        << "\n"  // blank: not a request
        << R"({"type":"ginv","id":"broken","matrix":[[1,2],[3)" << "\n"
        << R"({"type":"teleport","id":"nope"})" << "\n"
        << compact("stewart_fk.json") << "\n";
  }
  auto ids = [](const std::string& out, std::vector<std::string>* statuses) {
    std::vector<std::string> got;
    std::istringstream in(out);
    std::string line;
    while (std::getline(in, line)) {
      const auto j = nlohmann::json::parse(line, nullptr, false);
      EXPECT_FALSE(j.is_discarded()) << "not one JSON reply per line: " << line;
      if (j.is_discarded()) continue;
      got.push_back(j.value("id", std::string("?")));
      statuses->push_back(j.value("status", std::string("?")));
    }
    return got;
  };
  auto [c1, embedded] = RunCli("query --lines " + lines, /*stdout_only=*/true);
  auto [c2, remote] = RunCli("query --server --lines " + lines + " --domain " + std::to_string(TestDomain()), true);
  EXPECT_EQ(c1, 3) << embedded;  // two lines were not answerable
  EXPECT_EQ(c2, 3) << remote;
  std::vector<std::string> s1, s2;
  const auto got1 = ids(embedded, &s1), got2 = ids(remote, &s2);
  ASSERT_EQ(got1.size(), 5u) << embedded;
  EXPECT_EQ(got1, got2);
  EXPECT_EQ(got1[3], "nope");
  EXPECT_EQ(s1, (std::vector<std::string>{"OK", "OK", "INVALID_REQUEST", "INVALID_REQUEST", "OK"})) << embedded;
  EXPECT_EQ(embedded, remote);
  // Debug logs (CAIRN_LOG_LEVEL) go to stderr: stdout still carries only the replies, and the
  // client's log names each request it wrote and the cairnd readers it went to.
  const std::string remote_args = "query --server --lines " + lines + " --domain " + std::to_string(TestDomain());
  setenv("CAIRN_LOG_LEVEL", "debug", 1);
  auto [c4, debug_stdout] = RunCli(remote_args, /*stdout_only=*/true);
  auto [c5, debug_all] = RunCli(remote_args);
  unsetenv("CAIRN_LOG_LEVEL");
  EXPECT_EQ(c4, 3);
  EXPECT_EQ(debug_stdout, remote);
  EXPECT_NE(debug_all.find("request '" + got1[0] + "' written to 1 cairnd readers"), std::string::npos) << debug_all;
  // Several files: answered in order, exit 0 when every reply is OK.
  auto [c3, two] = RunCli("query " + ex + "ginv.json " + ex + "stewart_fk.json", true);
  EXPECT_EQ(c3, 0) << two;
  EXPECT_LT(two.find(nlohmann::json::parse(std::ifstream(ex + "ginv.json"))["id"].get<std::string>()),
            two.find(nlohmann::json::parse(std::ifstream(ex + "stewart_fk.json"))["id"].get<std::string>()));
}

// ---- "First contact": commands that lied or crashed

TEST(CairnCliTest, UnknownCommandsAndOutOfRangeFlagsAreNamed) {
  auto [code, out] = RunCli("frobnicate");
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find("unknown command 'frobnicate'"), std::string::npos) << out;
  EXPECT_NE(out.find("query"), std::string::npos) << out;  // the known commands are listed
  const std::string ex = std::string(CAIRN_SOURCE_DIR) + "/docs/examples/";
  auto [c1, o1] = RunCli("simulate-track --seconds -1");
  EXPECT_EQ(c1, 1) << "a usage error exits 1, as documented (CLI11's own codes were 105-109)";
  EXPECT_NE(o1.find("--seconds"), std::string::npos) << o1;
  EXPECT_EQ(code, 1);
  // Under --json a usage error is the same {"error", "exit_code"} object as any failure.
  auto [c1j, o1j] = RunCli("simulate-track --seconds -1 --json", true);
  EXPECT_EQ(c1j, 1);
  const auto usage = nlohmann::json::parse(o1j, nullptr, false);
  ASSERT_FALSE(usage.is_discarded()) << o1j;
  EXPECT_EQ(usage["exit_code"], 1);
  EXPECT_NE(usage["error"].get<std::string>().find("--seconds"), std::string::npos) << o1j;
  auto [cv, ov] = RunCli("--version", true);
  EXPECT_EQ(cv, 0);
  EXPECT_EQ(ov.rfind("cairn 0.", 0), 0u) << ov;
  auto [cb, ob] = RunCli("build-map --res", true);  // the map-building front parses its own flags
  EXPECT_EQ(cb, 1) << ob;
  auto [c2, o2] = RunCli("arm-map " + ex + "workspace_map_rr1207.json --reachable -5");
  EXPECT_NE(c2, 0);
  EXPECT_NE(o2.find("--reachable"), std::string::npos) << o2;
  const std::string d = std::string(CAIRN_SOURCE_DIR) + "/data/external/middlebury/cones/";
  auto [c3, o3] = RunCli("stereo " + d + "cones_left.png " + d + "cones_right.png --max-disparity 64 --out d.png");
  EXPECT_NE(c3, 0);
  EXPECT_NE(o3.find(".pfm"), std::string::npos) << o3;
  // A request file of another kind is refused by name, not run as something else.
  auto [c4, o4] = RunCli("workspace " + ex + "stewart_fk.json --out " + ::testing::TempDir() + "/ws");
  EXPECT_EQ(c4, 1);
  EXPECT_NE(o4.find("needs a \"stewart_workspace\" request, got \"stewart_fk\""), std::string::npos) << o4;
}

// A truncated ScanGraph used to abort build-map inside OctoMap (assertion, rc 134); a FIFO named
// as a map used to block the reader forever. Both are clean errors now.
TEST(CairnCliTest, TruncatedGraphsAndFifosAreCleanErrors) {
  const std::string whole = std::string(CAIRN_SOURCE_DIR) + "/data/external/octomap/spherical_scan.graph";
  const std::string cut = ::testing::TempDir() + "/cut_" + std::to_string(getpid()) + ".graph";
  {
    std::ifstream in(whole, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, 100000);
  }
  auto [code, out] = RunCli("build-map " + cut + " --out " + cut + ".bt");
  EXPECT_EQ(code, 1) << out;
  EXPECT_NE(out.find("not a complete OctoMap ScanGraph"), std::string::npos) << out;
  const std::string fifo = ::testing::TempDir() + "/fifo_" + std::to_string(getpid()) + ".bt";
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string request = ::testing::TempDir() + "/mqf_" + std::to_string(getpid()) + ".json";
  std::ofstream(request) << R"({"type":"map_query","id":"fifo","kind":"stats","map":")" << fifo << R"("})";
  auto [c2, o2] = RunCli("query " + request);
  EXPECT_EQ(c2, 3) << o2;
  EXPECT_NE(o2.find("not a regular file"), std::string::npos) << o2;
  ::unlink(fifo.c_str());
}

// OctoMap's own chatter ("Reading binary octree type OcTree") no longer lands in the JSON.
// Hostile CLI inputs of the second round (issue "Hostile input, second round", items 4, 6, 9):
// each is a clear refusal with an exit code, never SIGABRT/SIGSEGV, never gigabytes.
TEST(CairnCliTest, HostileCommandInputsAreRefusedNotCrashes) {
  const std::string dir = ::testing::TempDir() + "/hostile_cli_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  auto expect_refused = [](const std::string& args, const std::string& says) {
    auto [code, out] = RunCli(args);
    EXPECT_TRUE(code == 1 || code == 105) << args << " -> " << code << ": " << out;  // 105: CLI11's validation
    EXPECT_NE(out.find(says), std::string::npos) << args << ": " << out;
  };
  for (const char* radius : {"nan", "inf", "-5", "1e200"})
    expect_refused(std::string("render --radius ") + radius + " --out " + dir + "/r", "must be a finite number in [0");
  // Bench specs: a seed of the wrong type (an uncaught type_error), a radius CGAL cannot grow by,
  // a million planner names.
  const std::string field = R"({"name": "f", "random": {"seed": 3, "obstacles": 4, "vertices": 5})";
  std::ofstream(dir + "/seed.json") << R"({"problems": [)" << field << R"(}], "planners": ["RRTConnect"], "seed": "abc"})";
  expect_refused("bench-planners " + dir + "/seed.json --out " + dir + "/b1", "seed must be an integer in [1, 4294967295]");
  std::ofstream(dir + "/radius.json") << R"({"problems": [)" << field
                                      << R"(, "robot_radius": 1e200}], "planners": ["RRTConnect"]})";
  expect_refused("bench-planners " + dir + "/radius.json --out " + dir + "/b2", "robot_radius must be in (0, 1e4] m");
  {
    std::ofstream many(dir + "/many.json");
    many << R"({"problems": [)" << field << R"(}], "planners": [)";
    for (int i = 0; i < 1000000; ++i) many << (i ? "," : "") << "\"RRTConnect\"";
    many << "]}";
  }
  expect_refused("bench-planners " + dir + "/many.json --out " + dir + "/b3", "at most 64 planners, got 1000000");
  // A map of four points 3 km apart: billions of cells for a picture.
  std::ofstream(dir + "/far.xyz") << "0 0 0.5\n3000 0 0.5\n0 3000 0.5\n3000 3000 0.5\n";
  auto [built, built_out] = RunCli("build-map " + dir + "/far.xyz --out " + dir + "/far.bt --max-range -1");
  ASSERT_EQ(built, 0) << built_out;
  expect_refused("render --map " + dir + "/far.bt --top --out " + dir + "/far", "a picture draws at most 4000000");
  expect_refused("render --map " + dir + "/far.bt --z 0.5 --out " + dir + "/far", "a picture draws at most 4000000");
  // A tiles index: a FIFO (it blocked for ever), a resolution of 0, a crater 6 km wide.
  const std::string fifo = dir + "/index_fifo.json";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  expect_refused("map-merge " + fifo + " --out " + dir + "/m.bt", "is not a regular file");
  std::ofstream(dir + "/zero.json") << R"({"format": "cairn-tiles-1", "resolution": 0, "tiles": []})";
  expect_refused("map-merge " + dir + "/zero.json --out " + dir + "/m.bt", "resolution must be in (0.001, 100) m, got 0");
  std::ofstream(dir + "/crater.json") << R"({"format": "cairn-tiles-1", "resolution": 0.1, "tiles": [],
      "craters": [[[-3000, -3000], [3000, -3000], [3000, 3000], [-3000, 3000]]]})";
  expect_refused("map-merge " + dir + "/crater.json --out " + dir + "/m.bt", "voxels");
  std::ofstream(dir + "/typo.json") << R"({"format": "cairn-tiles-1", "resolution": 0.1, "tile": []})";
  expect_refused("map-merge " + dir + "/typo.json --out " + dir + "/m.bt", "unknown field tile; did you mean tiles?");
  // A job past its memory ceiling ends in a clear error, not the OOM killer (here a 1 cm map of
  // scan.dat under a 100 MiB ceiling; the map-building front and cairn-tools alike).
  // (Not under the sanitizers, which reserve terabytes of address space: no ceiling there.)
  if (!cairn::testing::kUnderSanitizers) {
    setenv("CAIRN_MEMORY_LIMIT_MB", "100", 1);
    expect_refused("build-map " + std::string(CAIRN_SOURCE_DIR) + "/data/external/octomap/scan.dat.bz2 --res 0.01 --out " +
                       dir + "/fine.bt --quiet",
                   "out of memory: the job needs more than its ceiling of 100 MiB");
    unsetenv("CAIRN_MEMORY_LIMIT_MB");
  }
  // The reachable set at a resolution its samples cannot be addressed at.
  expect_refused("arm-map " + std::string(CAIRN_SOURCE_DIR) + "/docs/examples/workspace_map_rr1207.json --out " + dir +
                     "/rr --reachable 1000 --resolution 1e-9",
                 "must be a finite number in [0.001");
}

TEST(CairnCliTest, MapQueriesPrintOnlyJson) {
  const std::string request = ::testing::TempDir() + "/mq_" + std::to_string(getpid()) + ".json";
  std::ofstream(request) << R"({"type":"map_query","id":"geb","kind":"stats","map":")" << CAIRN_SOURCE_DIR
                         << R"(/data/external/octomap/geb079.bt"})";
  auto [code, out] = RunCli("query " + request);  // stdout and stderr: nothing but the JSON
  EXPECT_EQ(code, 0) << out;
  const auto j = nlohmann::json::parse(out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << out;
  EXPECT_EQ(j["status"], "OK");
  EXPECT_GT(j["stats"]["occupied_leaves"].get<int>(), 1000);
  // A reply holds its kind's fields only: a ray cast says nothing of occupancy or statistics
  // (it carried "occupancy": -1, "probability": 0.5 and an all-zero stats block).
  std::ofstream(request) << R"({"type":"map_query","id":"ray","kind":"raycast","point":[0,0,1],"direction":[1,0,0],)"
                         << R"("max_range":30,"map":")" << CAIRN_SOURCE_DIR << R"(/data/external/octomap/geb079.bt"})";
  auto [code2, out2] = RunCli("query " + request);
  const auto ray = nlohmann::json::parse(out2, nullptr, false);
  ASSERT_FALSE(ray.is_discarded()) << out2;
  EXPECT_EQ(ray["kind"], "raycast") << out2;
  EXPECT_TRUE(ray.contains("hit")) << out2;
  for (const char* absent : {"occupancy", "probability", "stats", "voxels", "grid"})
    EXPECT_FALSE(ray.contains(absent)) << absent << " in " << out2;
}

// The top view's colours span the 1st-99th percentile of the occupied voxels' heights: the
// bundled drive's map has stray voxels down to -5.9 m, which made the colour bar span -5.9..1.4 m
// and every real structure one colour.
TEST(CairnCliTest, TopViewColoursIgnoreOutliers) {
  const std::string dir = ::testing::TempDir() + "/top_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  auto [built, out] = RunCli("build-map " + std::string(CAIRN_SOURCE_DIR) + "/data/world/sensors.cairnlog --out " + dir +
                             "/world.bt --quiet", true);
  ASSERT_EQ(built, 0) << out;
  EXPECT_LT(nlohmann::json::parse(out)["stats"]["min"][2].get<double>(), -5) << "the outliers this test is about";
  auto [code, top] = RunCli("render --map " + dir + "/world.bt --top --json --out " + dir + "/top", true);
  ASSERT_EQ(code, 0) << top;
  const auto j = nlohmann::json::parse(top, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << top;
  EXPECT_GT(j["z_band"][0].get<double>(), -1.0) << top;  // the crater columns reach -0.5 m
  EXPECT_NE(j["z_band_from"].get<std::string>().find("percentile"), std::string::npos) << top;
}

// A field only an embedded query reads (a path's or map_query's "map" file) is refused with
// --server instead of being dropped on the way to cairnd without a word.
TEST_F(CairndTest, ServerQueriesRefuseFieldsOnlyAnEmbeddedQueryReads) {
  StartServer();
  auto [code, out] = RunCli("query --server --domain " + std::to_string(TestDomain()) + " " +
                                std::string(CAIRN_SOURCE_DIR) + "/docs/examples/path_map.json",
                            true);
  EXPECT_EQ(code, 3) << out;
  const auto j = nlohmann::json::parse(out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << out;
  EXPECT_EQ(j["status"], "INVALID_REQUEST");
  EXPECT_EQ(j["id"], "past-the-post");
  EXPECT_NE(j["message"].get<std::string>().find("\"map\" is read by an embedded query only"), std::string::npos) << out;
}

// `--quiet` means quiet: OctoMap's fprintf chatter while reading a ScanGraph and writing the map
// (" done.") no longer reaches the terminal; what remains is the JSON report.
TEST(CairnCliTest, QuietBuildMapPrintsOnlyItsReport) {
  const std::string out = ::testing::TempDir() + "/quiet_" + std::to_string(getpid()) + ".bt";
  auto [code, text] = RunCli("build-map " + std::string(CAIRN_SOURCE_DIR) + "/data/external/octomap/spherical_scan.graph --out " +
                             out + " --quiet");
  EXPECT_EQ(code, 0) << text;
  const auto j = nlohmann::json::parse(text, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << text;
  EXPECT_NE(text.find("spherical_scan.graph"), std::string::npos);
}

// The command users run gives graph2tree's map byte for byte (the insertion, the .bt writer and the
// lean front together): OctoMap's scan.dat made into a ScanGraph by log2graph at 10 cm, and
// spherical_scan.graph at 5 cm (octomap-tools).
TEST(CairnCliTest, BuildMapWritesGraph2treesBytes) {
  const std::string dir = ::testing::TempDir() + "/g2t_" + std::to_string(getpid());
  const std::string data = std::string(CAIRN_SOURCE_DIR) + "/data/external/octomap/";
  ASSERT_EQ(std::system(("mkdir -p " + dir + " && (echo 'NODE 0 0 0 0 0 0'; bzcat " + data + "scan.dat.bz2) > " + dir +
                         "/scan.log && log2graph " + dir + "/scan.log " + dir + "/scan.graph > /dev/null")
                            .c_str()),
            0);
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const auto& [graph, res] : {std::pair<std::string, std::string>{dir + "/scan.graph", "0.1"},
                                   {data + "spherical_scan.graph", "0.05"}}) {
    const std::string ref = dir + "/ref.bt", out = dir + "/cairn.bt";
    ASSERT_EQ(std::system(("graph2tree -i " + graph + " -o " + ref + " -res " + res + " > /dev/null 2>&1").c_str()), 0);
    auto [code, text] = RunCli("build-map " + graph + " --res " + res + " --out " + out + " --quiet", true);
    ASSERT_EQ(code, 0) << text;
    const std::string expected = bytes(ref);
    EXPECT_GT(expected.size(), 1000u);
    EXPECT_TRUE(bytes(out) == expected) << graph << " at " << res << " m: the .bt differs from graph2tree's";
  }
}

TEST(CairnCliTest, ADriveWithoutObstaclesSaysSo) {
  const std::string dir = ::testing::TempDir() + "/drive_" + std::to_string(getpid());
  auto [code, out] = RunCli("simulate --route paper --no-obstacles --out " + dir, /*stdout_only=*/true);
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("no obstacles"), std::string::npos) << out;
  EXPECT_EQ(out.find("min obstacle clearance 0.000"), std::string::npos) << out;
}

// Machine-readable everywhere: every command that prints text takes --json and then prints one
// JSON object (stdout only, the chatter gone) whose exit_code is the process's, with the facts of
// its text lines; a failure is {"error", "exit_code"}. And the commands' --help show defaults.
TEST(CairnCliTest, EveryCommandPrintsOneJsonSummaryWithJson) {
  const std::string dir = ::testing::TempDir() + "/json_" + std::to_string(getpid());
  const std::string ex = std::string(CAIRN_SOURCE_DIR) + "/docs/examples/";
  const std::string map = std::string(CAIRN_SOURCE_DIR) + "/data/external/octomap/geb079.bt";
  struct Case {
    std::string args, key;  // a field the summary must have
  };
  const std::vector<Case> cases = {
      {"demo --out " + dir + "/demo", "drives"},
      {"simulate --route paper --no-obstacles --out " + dir + "/sim", "drives"},
      {"render --out " + dir + "/render", "files"},
      {"render --map " + map + " --top --z-band 0 2 --out " + dir + "/top", "occupied_columns"},
      {"render-platform " + ex + "stewart_twisted.json --out " + dir + "/platform", "violations"},
      {"simulate-track --seconds 2 --out " + dir + "/track", "rms"},
      {"simulate-arm --arm planar3r --seconds 0.2 --frame-every 1000 --out " + dir + "/arm", "arms"},
      {"arm-map " + ex + "workspace_map_laser_tracker.json --out " + dir + "/lt", "singular_cells"},
      {"map-export " + map + " --pcd " + dir + "/geb.pcd", "points"},
      {"query " + ex + "ginv.json", "inverse"},  // the reply itself, with exit_code
  };
  {
    // The demo says which route built the visibility graph and which reused it (it printed
    // "incl. graph build" for a reused graph).
    auto [code, out] = RunCli("demo --out " + dir + "/demo_graph --json", true);
    const auto demo = nlohmann::json::parse(out, nullptr, false);
    ASSERT_FALSE(demo.is_discarded()) << out;
    ASSERT_GE(demo["paths"].size(), 2u) << out;
    EXPECT_EQ(demo["paths"][0]["graph"], "built");
    EXPECT_EQ(demo["paths"][1]["graph"], "reused");
  }
  for (const auto& c : cases) {
    auto [code, out] = RunCli(c.args + " --json", /*stdout_only=*/true);
    const auto j = nlohmann::json::parse(out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << c.args << ":\n" << out;
    ASSERT_TRUE(j.is_object()) << c.args;
    EXPECT_EQ(j.value("exit_code", -1), code) << c.args;
    EXPECT_EQ(code, 0) << c.args << ":\n" << out;
    EXPECT_TRUE(j.contains(c.key)) << c.args << ": no \"" << c.key << "\" in\n" << out;
  }
  // The numbers are the ones the text says.
  auto [c1, text] = RunCli("simulate --route paper --no-obstacles --out " + dir + "/sim2", true);
  auto [c2, json] = RunCli("simulate --route paper --no-obstacles --out " + dir + "/sim3 --json", true);
  const auto drive = nlohmann::json::parse(json)["drives"][0];
  char replans[64];
  std::snprintf(replans, sizeof replans, "in %.1f s, %d replans", drive["time"].get<double>(), drive["replans"].get<int>());
  EXPECT_NE(text.find(replans), std::string::npos) << text << "\n" << json;
  EXPECT_TRUE(drive["min_obstacle_clearance"].is_null()) << "no obstacles: no clearance, not 0";
  auto [c3, failed] = RunCli("render-platform " + dir + "/missing.json --json", true);
  const auto f = nlohmann::json::parse(failed, nullptr, false);
  ASSERT_FALSE(f.is_discarded()) << failed;
  EXPECT_NE(c3, 0);
  EXPECT_EQ(f.value("exit_code", 0), c3);
  EXPECT_NE(f.value("error", std::string()).find("missing.json"), std::string::npos) << failed;
}

// `cairn query --repeat N`: one line of round-trip statistics instead of N replies, the counts
// adding up, and a request that fails every time counted as not OK with exit 3.
TEST(CairnCliTest, QueryRepeatPrintsRoundTripStatistics) {
  const std::string ex = std::string(CAIRN_SOURCE_DIR) + "/docs/examples/";
  auto [code, out] = RunCli("query --repeat 7 " + ex + "stewart_check.json", /*stdout_only=*/true);
  EXPECT_EQ(code, 0) << out;
  const auto j = nlohmann::json::parse(out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << out;
  EXPECT_EQ(j["repeat"], 7);
  EXPECT_EQ(j["ok"], 7);
  EXPECT_EQ(j["lost"], 0);
  EXPECT_EQ(j["type"], "stewart_check");
  EXPECT_GT(j["p50_us"].get<double>(), 0);
  EXPECT_LE(j["p50_us"].get<double>(), j["p99_us"].get<double>());
  EXPECT_LE(j["p99_us"].get<double>(), j["max_us"].get<double>());
  const std::string bad = ::testing::TempDir() + "/repeat_" + std::to_string(getpid()) + ".json";
  std::ofstream(bad) << R"({"type": "arm_fk", "id": "short", "chain": "rr1207", "q": [0, 0]})";
  auto [bad_code, bad_out] = RunCli("query --repeat 3 " + bad, true);
  EXPECT_EQ(bad_code, 3) << bad_out;
  const auto b = nlohmann::json::parse(bad_out, nullptr, false);
  ASSERT_FALSE(b.is_discarded()) << bad_out;
  EXPECT_EQ(b["not_ok"], 3);
  EXPECT_EQ(b["ok"], 0);
  EXPECT_NE(b.value("last_failure", std::string()).find("q"), std::string::npos) << bad_out;
}

TEST(CairnCliTest, HelpShowsEveryDefault) {
  for (const std::string sub : {"play", "simulate-track", "arm-map", "build-map", "render"}) {
    auto [code, help] = RunCli(sub + " --help", true);
    EXPECT_EQ(code, 0) << help;
    // Options with a default print it (CLI11 2.3): --ack-timeout FLOAT:FLOAT in [0.001 - 3600]=10
    std::istringstream lines(help);
    std::string line;
    int with_default = 0;
    while (std::getline(lines, line))
      if (line.find("  --") != std::string::npos && line.find('=') != std::string::npos) ++with_default;
    EXPECT_GE(with_default, 2) << sub << ":\n" << help;
  }
  auto [code, help] = RunCli("simulate-track --help", true);
  EXPECT_NE(help.find("--seconds FLOAT:FLOAT in [0.1 - 3600]=20"), std::string::npos) << help;
  EXPECT_NE(help.find("--out TEXT=out"), std::string::npos) << help;
  // cairnd and the tools too (their --help showed no defaults).
  auto run = [](const std::string& command) {
    FILE* p = popen((command + " 2>&1").c_str(), "r");
    std::string out;
    char buf[4096];
    while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    pclose(p);
    return out;
  };
  const std::string cairnd_help = run(std::string(CAIRND_PATH) + " --help");
  EXPECT_NE(cairnd_help.find("in [1 - 64]=2"), std::string::npos) << cairnd_help;  // --workers
  const std::string runway_help =
      run((std::filesystem::path(CAIRND_PATH).parent_path() / "make_runway").string() + " --help");
  EXPECT_NE(runway_help.find("=1993"), std::string::npos) << runway_help;
}

// `cairn bench-planners` (issue "Planner benchmarks", item 5): OMPL's Benchmark over a seeded
// field with the exact planner among OMPL's; every run is measured against the optimum, no
// planner beats it, every path is clear of the original craters, and Debian's
// ompl_benchmark_statistics reads the logs into Planner Arena's database with Cairn's properties.
TEST(CairnCliTest, BenchPlannersWritesLogsThatOmplReadsAndNoPlannerBeatsTheOptimum) {
  const std::string dir = ::testing::TempDir() + "/bp_" + std::to_string(getpid());
  const std::string spec = dir + ".json";
  // A planner under test over DDS: a cairnd answers cairn/path like any user's planner would.
  const int domain = TestDomain() + 3;
  testing::CairndProcess server;
  ASSERT_TRUE(server.Start({"--domain", std::to_string(domain), "--no-map"}, 30s)) << server.output();
  std::ofstream(spec) << R"({"problems": [{"name": "field", "random": {"seed": 3, "obstacles": 6, "vertices": 6},
                                            "robot_radius": 0.5},
                                           {"name": "arm", "kind": "arm", )" << kPlanarArm << R"(,
                                            "q_start": [0, 0, 0], "q_goal": [1.5707963267948966, 0, 0], "clearance": 0.02,
                                            "spheres": [{"center": [0.75, 0.75, 0], "radius": 0.15}]}],
                             "planners": ["visibility_graph", "RRTConnect", ")"
                      // Under the sanitizers our Eigen is configured apart from Debian's libompl's
                      // (EIGEN_MALLOC_ALREADY_ALIGNED, see CMakeLists.txt), and BIT*'s informed
                      // sampler then runs our Eigen instantiations on its matrices: UBSan reports
                      // a misaligned read inside libompl. Not a Cairn or OMPL bug; PRM* instead.
                      << (cairn::testing::kUnderSanitizers ? "PRMstar" : "BITstar") << R"(",
                                          {"service": "cairn/path", "domain": )"
                      << domain << R"(, "name": "cairnd_over_dds"}], "runs": 2, "time_limit": 0.3})";
  auto [code, out] = RunCli("bench-planners " + spec + " --out " + dir, /*stdout_only=*/true);
  ASSERT_EQ(code, 0) << out;
  const auto j = nlohmann::json::parse(out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << out;
  const auto& problem = j["problems"][0];
  const double optimum = problem["optimal_length"].get<double>();
  EXPECT_GT(optimum, 0);
  ASSERT_EQ(problem["planners"].size(), 4u) << out;
  for (const auto& p : problem["planners"]) {
    SCOPED_TRACE(p["planner"].get<std::string>());
    EXPECT_EQ(p["runs"], 2);
    EXPECT_TRUE(p["all_clear"].get<bool>());
    if (p["solved"].get<int>() > 0) {
      EXPECT_GE(p["ratio_p50"].get<double>(), 1.0 - 1e-9) << "shorter than the provably shortest path";
    }
  }
  EXPECT_EQ(problem["planners"][0]["planner"], "VisibilityGraph");
  EXPECT_EQ(problem["planners"][0]["solved"], 2);
  EXPECT_NEAR(problem["planners"][0]["ratio_p90"].get<double>(), 1.0, 1e-12);
  std::ifstream csv(dir + "/summary.csv");
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 7) << "header + one row per planner and problem (the arm problem: two OMPL planners)";
  // cairnd plans with the visibility graph too: over DDS it reaches the optimum in every run.
  EXPECT_EQ(problem["planners"][3]["planner"], "cairnd_over_dds");
  // A cairnd without a map answers `map` INVALID_REQUEST, saying why (before, it had no cairn/map
  // topic at all, and a client waited out its timeout).
  auto [save_code, save_out] = RunCli("map-save " + dir + "/none.bt --timeout 10 --domain " + std::to_string(domain));
  EXPECT_EQ(save_code, 1) << save_out;
  EXPECT_NE(save_out.find("keeps no world map"), std::string::npos) << save_out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/none.bt"));
  EXPECT_EQ(problem["planners"][3]["solved"], 2);
  EXPECT_NEAR(problem["planners"][3]["ratio_p90"].get<double>(), 1.0, 1e-9);
  server.Stop(SIGTERM, 10s);
  EXPECT_TRUE(std::filesystem::exists(dir + "/field.png"));
  for (const char* box : {"/field_time.png", "/field_ratio.png", "/arm_time.png"})
    EXPECT_GT(std::filesystem::file_size(dir + box), 1000u) << box;
  // The arm problem: OMPL's planners in joint space (the plane-only planners skipped, and said so),
  // every solved run's path re-checked clear.
  const auto& arm = j["problems"][1];
  EXPECT_EQ(arm["kind"], "arm");
  EXPECT_EQ(arm["skipped"].size(), 2u) << arm.dump();
  ASSERT_EQ(arm["planners"].size(), 2u) << arm.dump();
  for (const auto& p : arm["planners"]) {
    EXPECT_EQ(p["runs"], 2);
    EXPECT_TRUE(p["all_clear"].get<bool>()) << p.dump();
  }
  EXPECT_EQ(arm["planners"][0]["solved"], 2) << "RRTConnect solves the planar arm problem in 0.3 s";
  EXPECT_GT(arm["planners"][0]["length_p50"].get<double>(), M_PI / 2);
  const std::string arm_import = "ompl_benchmark_statistics " + dir + "/arm.log -d " + dir + "_arm.db > /dev/null 2>&1";
  EXPECT_EQ(std::system(arm_import.c_str()), 0) << arm_import;
  // Planner Arena's importer (Debian ompl-demos) reads the log; the database holds every planner,
  // every run and Cairn's extra properties.
  const std::string db = dir + ".db";
  const std::string import = "ompl_benchmark_statistics " + dir + "/field.log -d " + db + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(import.c_str()), 0) << import;
  const std::string query =
      "python3 -c \"import sqlite3; c = sqlite3.connect('" + db +
      "'); print(len(c.execute('select * from plannerConfigs').fetchall()), c.execute('select count(*) from runs').fetchone()[0], "
      "c.execute('select count(*) from runs where optimal_length > 0 and (solved = 0 or optimality_ratio >= 0.999999999)').fetchone()[0])\"";
  FILE* p = popen(query.c_str(), "r");
  char buf[256] = {0};
  ASSERT_NE(fgets(buf, sizeof buf, p), nullptr);
  pclose(p);
  EXPECT_EQ(std::string(buf), "4 8 8\n") << "planner configs, runs, runs with the optimum and a ratio >= 1";
  // Planner Arena's data is real: the OMPL version (Debian's build leaves OMPL_VERSION empty, so
  // the log said "OMPL version " and the database stored the text "OMPL version"), clearances
  // from the obstacle distances (0 in every run before), and p50 of two runs is their mean
  // (type-7 quantiles; it was the larger one).
  const std::string facts =
      "python3 -c \"import sqlite3; c = sqlite3.connect('" + db +
      "'); print(c.execute('select version from experiments').fetchone()[0]); "
      "print(c.execute('select count(*) from runs where solved = 1 and solution_clearance > 0').fetchone()[0], "
      "c.execute('select count(*) from runs where solved = 1').fetchone()[0]); "
      "print(repr(c.execute('select avg(time) from runs join plannerConfigs on runs.plannerid = plannerConfigs.id "
      "where plannerConfigs.name = \\\"geometric_VisibilityGraph\\\"').fetchone()[0]))\"";
  FILE* f = popen(facts.c_str(), "r");
  std::string text;
  while (fgets(buf, sizeof buf, f)) text += buf;
  pclose(f);
  std::istringstream lines(text);
  std::string version;
  std::getline(lines, version);
  int clear = -1, solved = -2;
  double mean_time = -1;
  lines >> clear >> solved >> mean_time;
  EXPECT_EQ(version, "OMPL 1.5.2") << text;  // the importer's "<library> <version>"
  EXPECT_EQ(clear, solved) << "solved runs with a positive clearance, of all solved runs: " << text;
  EXPECT_GT(solved, 0) << text;
  EXPECT_NEAR(problem["planners"][0]["time_p50"].get<double>(), mean_time, 1e-9 + 1e-6 * mean_time) << text;
}

}  // namespace
}  // namespace cairn::services
