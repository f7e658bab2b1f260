// Work budgets (Hostile input, item 2): a request whose implied work is far past what a served
// query may cost is INVALID_REQUEST naming the bound, before any of the work is done; a request
// inside the budget is answered as before.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/status_testing.h"
#include "cairn/perception/world_model.h"
#include "cairn/services/arm_queries.h"
#include "cairn/services/json_codec.h"
#include "cairn/services/map_queries.h"
#include "cairn/services/handlers.h"
#include "cairn/services/stewart_queries.h"

namespace cairn::services {
namespace {

TEST(WorkBudgetTest, WorkspaceMapCellsTimesDofTimesRows) {
  WorkspaceMapRequestMsg r;
  std::string error;
  ASSERT_TRUE(cairn::testing::IsOk(ParseWorkspaceMapRequest(
      R"({"type":"workspace_map","id":"big","chain":"rr1207","joints":[1,2],"cells":[2000,2000],"measure":"condition"})", &r)))
      << error;
  auto reply = HandleWorkspaceMap(r);
  EXPECT_EQ(reply.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(reply.message.find("exceeds 25000000"), std::string::npos) << reply.message;
  EXPECT_EQ(reply.id, "big");
  r.cells_i = r.cells_j = 40;
  reply = HandleWorkspaceMap(r);
  EXPECT_EQ(reply.status, QueryStatus::kOk) << reply.message;
}

std::string StateTransferJson(int n, int steps) {
  std::ostringstream s;
  s << R"({"type":"state_transfer","id":"st","steps":)" << steps << R"(,"Ad":[)";
  for (int i = 0; i < n; ++i) {
    s << (i ? "," : "") << "[";
    for (int j = 0; j < n; ++j) s << (j ? "," : "") << (i == j ? 0.5 : (j == i + 1 ? 1.0 : 0.0));
    s << "]";
  }
  s << R"(],"Bd":[)";
  for (int i = 0; i < n; ++i) s << (i ? "," : "") << "[" << (i == n - 1 ? 1 : 0) << "]";
  s << R"(],"x0":[)";
  for (int i = 0; i < n; ++i) s << (i ? "," : "") << 0;
  s << R"(],"xf":[)";
  for (int i = 0; i < n; ++i) s << (i ? "," : "") << 1;
  s << "]}";
  return s.str();
}

TEST(WorkBudgetTest, StateTransferStepsTimesStatesCubed) {
  StateTransferRequestMsg r;
  {
    const auto st = ParseStateTransferRequest(StateTransferJson(200, 1000), &r);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  auto reply = HandleStateTransfer(r);
  EXPECT_EQ(reply.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(reply.message.find("exceeds 2000000000"), std::string::npos) << reply.message;
  // A chain of integrators is controllable in n steps: inside the budget, solved exactly.
  {
    const auto st = ParseStateTransferRequest(StateTransferJson(8, 8), &r);
    ASSERT_TRUE(st.ok()) << st.message();
  }
  reply = HandleStateTransfer(r);
  EXPECT_EQ(reply.status, QueryStatus::kOk) << reply.message;
}

TEST(WorkBudgetTest, PerturbationCalibrationMeasurementsTimesIterations) {
  std::ifstream in(std::string(CAIRN_SOURCE_DIR) + "/docs/examples/stewart_calibrate.json");
  std::stringstream text;
  text << in.rdbuf();
  StewartCalibrateRequestMsg r;
  ASSERT_TRUE(cairn::testing::IsOk(ParseStewartCalibrateRequest(text.str(), &r)));
  const auto base = r.measurements;
  while (r.measurements.size() < 5000) r.measurements.insert(r.measurements.end(), base.begin(), base.end());
  r.method = "perturbation";
  r.max_iterations = 100;
  auto reply = Answer<StewartCalibrateQuery>(r, QueryContext{});
  EXPECT_EQ(reply.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(reply.message.find("exceeds 50000"), std::string::npos) << reply.message;
  r.method = "leg_residual";  // Ceres on the leg residuals: no forward solves, no such bound
  reply = Answer<StewartCalibrateQuery>(r, QueryContext{});
  EXPECT_EQ(reply.status, QueryStatus::kOk) << reply.message;
}

TEST(WorkBudgetTest, MapSliceCells) {
  perception::WorldModel map(0.1);
  MapQueryRequestMsg r;
  std::string error;
  ASSERT_TRUE(cairn::testing::IsOk(ParseMapQueryRequest(R"({"type":"map_query","id":"s","kind":"slice","z":0.5,"min":[0,0,0],"max":[300,300,1]})",
                                   &r)))
      << error;
  auto reply = HandleMapQuery(r, map);
  EXPECT_EQ(reply.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(reply.message.find("larger than 4000000 cells"), std::string::npos) << reply.message;
  r.max = Eigen::Vector3d(100, 100, 1);
  reply = HandleMapQuery(r, map);
  EXPECT_EQ(reply.status, QueryStatus::kOk) << reply.message;
  EXPECT_EQ(reply.grid.width * reply.grid.height, 1000 * 1000);
}

}  // namespace
}  // namespace cairn::services
