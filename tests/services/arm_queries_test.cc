// The arm queries' JSON contract: what is accepted, what is rejected and why.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "common/status_testing.h"
#include "cairn/services/arm_queries.h"
#include "cairn/services/handlers.h"
#include "cairn/services/arm_messages.h"

namespace cairn::services {
namespace {

using nlohmann::json;

template <typename Req, typename Parse, typename Handle, typename ToJson>
json Run(const std::string& text, Parse parse, Handle handle, ToJson to_json) {
  Req r;
  if (Status parsed = parse(text, &r); !parsed.ok()) return json{{"status", "PARSE_ERROR"}, {"message", parsed.message()}};
  return json::parse(to_json(handle(r)));
}
json Singularity(const std::string& t) {
  return Run<SingularityRequestMsg>(t, ParseSingularityRequest, HandleSingularity, SingularityReplyToJson);
}
json NullSpace(const std::string& t) {
  return Run<NullSpaceStepRequestMsg>(t, ParseNullSpaceStepRequest, HandleNullSpaceStep, NullSpaceStepReplyToJson);
}
json Transfer(const std::string& t) {
  return Run<StateTransferRequestMsg>(t, ParseStateTransferRequest, HandleStateTransfer, StateTransferReplyToJson);
}
json Map(const std::string& t) {
  return Run<WorkspaceMapRequestMsg>(t, ParseWorkspaceMapRequest, HandleWorkspaceMap, WorkspaceMapReplyToJson);
}

const char* kPlanar2R = R"({"dh": [{"joint": "R", "a": 1.0}, {"joint": "R", "a": 0.5}]})";

TEST(ArmQueries, SingularityOfPlanar2RAtStretchedAndBent) {
  const std::string chain = kPlanar2R;
  auto j = Singularity(R"({"type":"singularity","id":"s","chain":)" + chain + R"(,"q":[0.3,0.0]})");
  EXPECT_EQ(j["status"], "OK");
  EXPECT_EQ(j["id"], "s");
  // In twist space the wz row keeps rank 2 (no manipulator singularity), but the position task
  // space vx-vy loses rank when stretched (2B/1: task-space related singularity).
  EXPECT_EQ(j["rank"], 2);
  EXPECT_EQ(j["singular"], false);
  EXPECT_EQ(j["minors"].size(), 15u);
  for (const auto& m : j["minors"]) {
    if (m["rows"] == json::array({"vx", "vy"})) {
      EXPECT_EQ(m["singular"], true);
    }
  }
  j = Singularity(R"({"type":"singularity","chain":)" + chain + R"(,"q":[0.3,0.8]})");
  EXPECT_EQ(j["rank"], 2);
  EXPECT_EQ(j["singular"], false);
  // The vx-vy minor of the base-frame Jacobian at the tool is a1 a2 sin(theta2).
  for (const auto& m : j["minors"]) {
    if (m["rows"] == json::array({"vx", "vy"})) {
      EXPECT_NEAR(m["det"].get<double>(), 0.5 * std::sin(0.8), 1e-12);
    }
  }
  j = Singularity(R"({"type":"singularity","chain":)" + chain + R"(,"symbolic":true})");
  EXPECT_EQ(j["status"], "OK") << j.dump();
  EXPECT_EQ(j["surface"], "none") << j.dump();
  bool found = false;
  for (const auto& m : j["minors"]) {
    if (m["rows"] == json::array({"vx", "vy"})) {
      found = true;
      EXPECT_EQ(m["expr"], "1/2*s2") << m.dump();
    }
  }
  EXPECT_TRUE(found);
}

TEST(ArmQueries, SingularityRejectsBadInput) {
  for (const std::string body : {
           R"("chain":{"dh":[]},"q":[])",                                       // 0 joints
           R"("chain":{"dh":[{"joint":"X"}]},"q":[0])",                         // joint type
           R"("chain":{"dh":[{"joint":"R","a":"NaN"}]},"q":[0])",               // NaN parameter
           R"("chain":{"dh":[{"joint":"R"}]},"q":["NaN"])",                     // NaN q
           R"("chain":{"dh":[{"joint":"R"}]},"q":[0, 1])",                      // q size
           R"("chain":{"dh":[{"joint":"R"}]})",                                 // no q, numeric
           R"("chain":{"dh":[{"joint":"R","a":"a1"}]},"q":[0])",                // names need symbolic
           R"("chain":{"dh":[{"joint":"R"}]},"q":[0],"frame":5)",               // frame
           R"("chain":{"dh":[{"joint":"R"}]},"q":[0],"weights":[1,1,1,1,1,-1])",  // weights
           R"("chain":"no_such_arm","q":[0])"}) {
    const auto j = Singularity(R"({"type":"singularity","id":"bad",)" + body + "}");
    EXPECT_TRUE(j["status"] == "INVALID_REQUEST" || j["status"] == "PARSE_ERROR") << body << " -> " << j.dump();
    EXPECT_FALSE(j["message"].get<std::string>().empty());
  }
}

TEST(ArmQueries, NullSpaceStepModesAndValidation) {
  const std::string head = R"({"type":"null_space_step","chain":"rr1207","q":[0.3,0.7,-0.2,1.1,0.4,-0.6,0.2],)";
  auto j = NullSpace(head + R"("velocity":[0.05,0,0]})");
  EXPECT_EQ(j["status"], "OK");
  EXPECT_EQ(j["mode"], 1);
  EXPECT_EQ(j["min_clearance"], "Infinity");
  EXPECT_LT(j["task_residual"].get<double>(), 1e-9);
  j = NullSpace(head + R"("target":[0.4,0.3,0.5],"spheres":[{"center":[2,2,2],"radius":0.1}]})");
  EXPECT_EQ(j["mode"], 1);
  EXPECT_GT(j["min_clearance"].get<double>(), 1.0);
  for (const std::string bad : {R"("velocity":[0.05,0]})", R"("velocity":["NaN",0,0]})", R"("skin":[{"link":9,"position":[0,0,0],"normal":[0,0,1],"range":0.1}],"velocity":[0,0,0]})",
                                R"("velocity":[0,0,0],"gains":{"threshold":0.5}})", R"("velocity":[0,0,0],"spheres":[{"center":[0,0,0],"radius":-1}]})",
                                R"("velocity":[0,0,0],"octree":"/nonexistent.bt"})", R"("task":"orbit","velocity":[0,0,0]})", "}"}) {
    j = NullSpace(head + bad);
    EXPECT_TRUE(j["status"] == "INVALID_REQUEST" || j["status"] == "PARSE_ERROR") << bad << " -> " << j.dump();
  }
}

// A moving obstacle heading for the arm is seen through its predicted positions.
TEST(ArmQueries, NullSpaceStepSeesPredictedMovingObstacles) {
  const std::string head = R"({"type":"null_space_step","chain":"rr1207","q":[0.3,0.7,-0.2,1.1,0.4,-0.6,0.2],"velocity":[0.05,0,0],)";
  // Now 0.6 m from the elbow region, closing at 1 m/s: within range of the skin model in 0.5 s.
  auto j = NullSpace(head + R"("moving_obstacles":[{"position":[0.25,0.65,0.72],"velocity":[0,-1,0],"radius":0.05}],"moving_horizon":0.0})");
  ASSERT_EQ(j["status"], "OK") << j.dump();
  EXPECT_EQ(j["mode"], 1);
  j = NullSpace(head + R"("moving_obstacles":[{"position":[0.25,0.65,0.72],"velocity":[0,-1,0],"radius":0.05}],"moving_horizon":0.5})");
  ASSERT_EQ(j["status"], "OK") << j.dump();
  EXPECT_GE(j["mode"].get<int>(), 2);
  EXPECT_LT(j["min_clearance"].get<double>(), 0.35);
  j = NullSpace(head + R"("moving_obstacles":[{"position":[0.25,0.65,0.72],"radius":-1}]})");
  EXPECT_EQ(j["status"], "INVALID_REQUEST");
}

TEST(ArmQueries, StateTransferNoSolutionWhenUncontrollable) {
  // A double integrator driven only on position cannot set velocity in one step.
  auto j = Transfer(R"({"type":"state_transfer","Ad":[[1,1],[0,1]],"Bd":[[1],[0]],"x0":[0,0],"xf":[1,1],"steps":1})");
  EXPECT_EQ(j["status"], "NO_SOLUTION") << j.dump();
  EXPECT_EQ(j["rank"], 1);
  j = Transfer(R"({"type":"state_transfer","Ad":[[1,1],[0,1]],"Bd":[[0.5],[1]],"x0":[0,0],"xf":[1,0],"steps":2})");
  EXPECT_EQ(j["status"], "OK");
  for (const std::string bad : {R"("A":[[0,1],[0,0]],"B":[[0],[1]],"T":0,"x0":[0,0],"xf":[1,0],"steps":2)",
                                R"("Ad":[[1,1],[0,1]],"Bd":[[0.5],[1]],"x0":[0,0],"xf":[1,0],"steps":2,"metric_state":[[1,2],[2,1]])",
                                R"("Ad":[[1,1],[0,1]],"Bd":[[0.5],[1]],"x0":[0,0],"xf":[1,0],"steps":2,"inverse":"magic")",
                                R"("Ad":[[1,1],[0,1]],"Bd":[[0.5],[1]],"x0":[0,0],"xf":[1,0],"steps":1.5)"}) {
    j = Transfer(R"({"type":"state_transfer",)" + bad + "}");
    EXPECT_TRUE(j["status"] == "INVALID_REQUEST" || j["status"] == "PARSE_ERROR") << bad << " -> " << j.dump();
  }
}

TEST(ArmQueries, WorkspaceMapShapesAndValidation) {
  auto j = Map(R"({"type":"workspace_map","chain":)" + std::string(kPlanar2R) +
               R"(,"cells":[40,30],"task":"planar","measure":"manipulability"})");
  ASSERT_EQ(j["status"], "OK") << j.dump();
  EXPECT_EQ(j["values"].size(), 30u);
  EXPECT_EQ(j["values"][0].size(), 40u);
  EXPECT_NEAR(j["max"].get<double>(), 0.5, 0.01);  // a1 a2 |sin theta2| <= 0.5
  for (const std::string bad : {R"("cells":[1,30])", R"("joints":[0,0])", R"("ranges":[[1,0],[0,1]])", R"("measure":"beauty")",
                                R"("rows":["vq"])", R"("q":[0])"}) {
    j = Map(R"({"type":"workspace_map","chain":)" + std::string(kPlanar2R) + "," + bad + "}");
    EXPECT_TRUE(j["status"] == "INVALID_REQUEST" || j["status"] == "PARSE_ERROR") << bad << " -> " << j.dump();
  }
}


// Issue "Hostile input": a sphere of radius 1e300 reached an FCL GJK/EPA assertion and, over DDS,
// aborted cairnd. Sizes and positions are bounded before any shape reaches FCL.
TEST(ArmQueriesHostile, HugeObstaclesAreRefusedBeforeFcl) {
  const std::string head = R"({"type":"null_space_step","chain":"rr1207","q":[0.3,0.7,-0.2,1.1,0.4,-0.6,0.2],"velocity":[0.05,0,0],)";
  for (const std::string tail : {R"("spheres":[{"center":[0.5,0,0.5],"radius":1e300}]})",
                                 R"("spheres":[{"center":[1e200,0,0.5],"radius":0.1}]})",
                                 R"("boxes":[{"center":[0.5,0,0.5],"size":[1e300,1,1]}]})",
                                 R"("moving_obstacles":[{"position":[0.5,0,0.5],"radius":1e300}]})"}) {
    const json r = NullSpace(head + tail);
    EXPECT_EQ(r["status"], "INVALID_REQUEST") << tail << " -> " << r.dump();
  }
  // The largest allowed sphere still gets a real answer.
  const json ok = NullSpace(head + R"("spheres":[{"center":[5,0,0.5],"radius":1000}]})");
  EXPECT_EQ(ok["status"], "OK") << ok.dump();
}

TEST(ArmQueriesHostile, ObstacleCountsAreBounded) {
  std::string spheres;
  for (int i = 0; i < 10001; ++i) spheres += std::string(i ? "," : "") + R"({"center":[3,0,0],"radius":0.1})";
  const json r = NullSpace(R"({"type":"null_space_step","chain":"rr1207","q":[0.3,0.7,-0.2,1.1,0.4,-0.6,0.2],"velocity":[0.05,0,0],"spheres":[)" +
                           spheres + "]}");
  EXPECT_EQ(r["status"], "INVALID_REQUEST");
  EXPECT_NE(r["message"].get<std::string>().find("10000"), std::string::npos) << r.dump();
}

// A symbolic singularity of a 6-joint chain whose a and d are all names swelled GiNaC's
// expressions until cairnd died (SIGSEGV). The work budget refuses it at once.
TEST(ArmQueriesHostile, SymbolicSwellIsRefused) {
  std::string dh;
  for (int i = 1; i <= 6; ++i)
    dh += std::string(i > 1 ? "," : "") + R"({"joint":"R","d":"d)" + std::to_string(i) + R"(","a":"a)" +
          std::to_string(i) + R"(","alpha":1.5707963267948966})";
  const json r = Singularity(R"({"type":"singularity","chain":{"dh":[)" + dh + R"(]},"symbolic":true})");
  EXPECT_EQ(r["status"], "INVALID_REQUEST") << r.dump();
  EXPECT_NE(r["message"].get<std::string>().find("work limit"), std::string::npos) << r.dump();
}

// Integers come from JSON numbers; an 80-digit one (or 1e300) must not be cast to int.
TEST(ArmQueriesHostile, HugeIntegersAreRejectedByName) {
  const json r = NullSpace(R"({"type":"null_space_step","chain":"rr1207","q":[0.3,0.7,-0.2,1.1,0.4,-0.6,0.2],"velocity":[0.05,0,0],)"
                           R"("obstacles":[{"link":100000000000000000000000000000000000000000000000000000000000000000000000000000000,"point":[0,0,0],"obstacle":[1,0,0]}]})");
  EXPECT_EQ(r["status"], "PARSE_ERROR");
  EXPECT_NE(r["message"].get<std::string>().find("obstacles[0].link"), std::string::npos) << r.dump();
  const json w = Map(R"({"type":"workspace_map","chain":"rr1207","joints":[1e300,2]})");
  EXPECT_EQ(w["status"], "PARSE_ERROR") << w.dump();
}

// Unknown fields are errors naming the nearest known one (they used to be ignored).
TEST(ArmQueriesJson, UnknownFieldsAreNamed) {
  const json r = NullSpace(R"({"type":"null_space_step","chain":"rr1207","q":[0.3,0.7,-0.2,1.1,0.4,-0.6,0.2],"velocity":[0.05,0,0],"spheres":[{"centre":[1,0,0],"radius":0.1}]})");
  EXPECT_EQ(r["status"], "PARSE_ERROR");
  EXPECT_NE(r["message"].get<std::string>().find("unknown field spheres[0].centre; did you mean center?"), std::string::npos)
      << r.dump();
  const json s = Singularity(R"({"type":"singularity","chain":"rr1207","q":[0,0,0,0,0,0,0],"symbolik":true})");
  EXPECT_NE(s["message"].get<std::string>().find("did you mean symbolic?"), std::string::npos) << s.dump();
}

// arm_fk, the first query added through the recipe of docs/design.md (declared fields only):
// its pose is the chain's forward kinematics, its Jacobian the numeric one, for seeded random q.
TEST(ArmFk, PoseAndJacobianAgreeWithTheChainForRandomJointVectors) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (const char* preset : {"rr1207", "stanford", "puma600_planar"}) {
    ArmFkRequestMsg request;
    request.chain.preset = preset;
    ArmChainMsg resolved = request.chain;
    {
    const auto st = ResolveArmChain(&resolved);
    ASSERT_TRUE(st.ok()) << st.message();
  }
    const int n = static_cast<int>(resolved.chain.joints.size());
    for (int trial = 0; trial < 20; ++trial) {
      request.q = Eigen::VectorXd::NullaryExpr(n, [&] { return 0.5 * angle(rng); });
      request.all_frames = true;
      const ArmFkReplyMsg reply = Answer<ArmFkQuery>(request, QueryContext{});
      ASSERT_EQ(reply.status, QueryStatus::kOk) << preset << ": " << reply.message;
      const Eigen::Matrix4d X_0n = geometry::ForwardKinematics(resolved.chain, request.q).matrix();
      EXPECT_TRUE(reply.pose.isApprox(X_0n, 1e-12)) << preset;
      const Eigen::Vector3d p_0n = X_0n.block(0, 3, 3, 1);
      EXPECT_LT((reply.position - p_0n).norm(), 1e-12) << preset;
      ASSERT_EQ(static_cast<int>(reply.frames.size()), n);
      EXPECT_TRUE(reply.frames.back().isApprox(reply.pose, 1e-12));
      const Eigen::MatrixXd J_numeric = geometry::NumericJacobian(resolved.chain, request.q, n, 0);
      ASSERT_EQ(reply.jacobian.rows(), 6);
      ASSERT_EQ(reply.jacobian.cols(), n);
      EXPECT_LT((reply.jacobian - J_numeric).cwiseAbs().maxCoeff(), 1e-6) << preset << " trial " << trial;
    }
  }
}

TEST(ArmFk, JsonContractAndRejections) {
  ArmFkRequestMsg r;
  std::string error;
  error = ParseArmFkRequest(R"({"id": "a", "chian": "rr1207", "q": [0]})", &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(r.id, "a");
  EXPECT_EQ(error, "unknown field chian; did you mean chain?");
  error = ParseArmFkRequest(R"({"id": "b", "chain": "rr1207"})", &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(error, "missing field q");
  error = ParseArmFkRequest(R"({"id": "c", "chain": "rr1207", "q": [0, "x"]})", &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(error, "q[1] must be a number, got \"x\"");
  ASSERT_TRUE(cairn::testing::IsOk(ParseArmFkRequest(R"({"id": "d", "chain": "rr1207", "q": [0, 0, "NaN", 0, 0, 0, 0]})", &r)))
      << error;
  const ArmFkReplyMsg nan = Answer<ArmFkQuery>(r, QueryContext{});
  EXPECT_EQ(nan.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(nan.message.find("q[2]"), std::string::npos) << nan.message;
  ASSERT_TRUE(cairn::testing::IsOk(ParseArmFkRequest(R"({"id": "e", "chain": "rr1207", "q": [0, 0]})", &r)));
  EXPECT_EQ(Answer<ArmFkQuery>(r, QueryContext{}).status, QueryStatus::kInvalidRequest);  // 7 joints, 2 values
  // A failed reply carries only id, status and message.
  const json failed = json::parse(ArmFkReplyToJson(nan));
  EXPECT_EQ(failed.size(), 3u) << failed.dump();
  // The request's own JSON form reads back to the same message.
  ArmFkRequestMsg table;
  ASSERT_TRUE(cairn::testing::IsOk(ParseArmFkRequest(R"({"id": "f", "chain": {"dh": [{"joint": "P", "d": 0.5, "alpha": 1.25},
      {"a": 2}], "limits": [[0, 1], [-3, 3]]}, "q": [0.25, -1], "all_frames": true})", &table)));
  ArmFkRequestMsg back;
  ASSERT_TRUE(cairn::testing::IsOk(ParseArmFkRequest(RequestFieldsToJson(table, "arm_fk"), &back)));
  EXPECT_EQ(back.id, "f");
  EXPECT_TRUE(back.q.isApprox(table.q));
  EXPECT_TRUE(back.all_frames);
  ASSERT_EQ(back.chain.chain.joints.size(), 2u);
  EXPECT_EQ(back.chain.chain.joints[0].type, geometry::JointType::kPrismatic);
  EXPECT_EQ(back.chain.chain.joints[0].alpha, 1.25);
  EXPECT_EQ(back.chain.chain.limits[1].second, 3.0);
}

}  // namespace
}  // namespace cairn::services
