#include <gtest/gtest.h>

#include "common/status_testing.h"
#include "cairn/services/handlers.h"
#include "cairn/services/ginv_queries.h"
#include "cairn/services/ginv_messages.h"

namespace cairn::services {
namespace {

TEST(GinvQueryTest, WeightedRankOneExampleByHand) {
  // J = f c with f = [1; 2], c = [1 2 3], Mq = diag(2, 1, 1), Mv = I:
  // J# = Mq^-1 c^T (c Mq^-1 c^T)^-1 (f^T f)^-1 f^T = [0.5 2 3]^T [1 2] / (13.5 * 5).
  GinvRequestMsg r;
  ASSERT_TRUE(cairn::testing::IsOk(ParseGinvRequest(R"({"type":"ginv","id":"g","matrix":[[1,2,3],[2,4,6]],
      "metric_domain":[[2,0,0],[0,1,0],[0,0,1]]})", &r)));
  const GinvReplyMsg reply = HandleGinv(r);
  ASSERT_EQ(reply.status, QueryStatus::kOk) << reply.message;
  EXPECT_EQ(reply.rank, 1);
  Eigen::MatrixXd expected(3, 2);
  expected << 0.5, 1.0, 2.0, 4.0, 3.0, 6.0;
  expected /= 67.5;
  EXPECT_LT((reply.inverse - expected).norm(), 1e-14);
}

TEST(GinvQueryTest, BadInputIsInvalidRequest) {
  GinvRequestMsg r;
  std::string error;
  ASSERT_TRUE(cairn::testing::IsOk(ParseGinvRequest(R"({"id":"a","matrix":[[1,0],[0,1]],"metric_range":[[1,0,0],[0,1,0],[0,0,1]]})",
                               &r)));
  GinvReplyMsg reply = Answer<GinvQuery>(r, QueryContext{});
  EXPECT_EQ(reply.status, QueryStatus::kInvalidRequest);
  EXPECT_NE(reply.message.find("metric_range must be 2x2"), std::string::npos) << reply.message;
  ASSERT_TRUE(cairn::testing::IsOk(ParseGinvRequest(R"({"id":"b","matrix":[[1,0],[0,1]],"metric_domain":[[1,0],[0,-1]]})",
                               &r)));
  EXPECT_EQ(Answer<GinvQuery>(r, QueryContext{}).status, QueryStatus::kInvalidRequest);
  ASSERT_TRUE(cairn::testing::IsOk(ParseGinvRequest(R"({"id":"c","matrix":[["NaN",0]]})", &r)));
  EXPECT_EQ(Answer<GinvQuery>(r, QueryContext{}).status, QueryStatus::kInvalidRequest);
  error = ParseGinvRequest(R"({"id":"d","matrix":[[1,2],[3]]})", &r).message();
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("row 1"), std::string::npos);
  EXPECT_FALSE(ParseGinvRequest(R"({"id":"e","matrix":[]})", &r).ok());
}

}  // namespace
}  // namespace cairn::services
