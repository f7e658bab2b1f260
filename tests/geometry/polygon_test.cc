#include "cairn/geometry/polygon.h"

#include <gtest/gtest.h>

#include <limits>

namespace cairn::geometry {
namespace {

const Ring kSquare = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

TEST(ValidatePolygonTest, AcceptsSimplePolygonsOfEitherOrientation) {
  EXPECT_TRUE(ValidatePolygon(kSquare, 0).ok());
  Ring cw(kSquare.rbegin(), kSquare.rend());
  EXPECT_TRUE(ValidatePolygon(cw, 0).ok());
  const Ring concave = {{0, 0}, {4, 0}, {4, 4}, {2, 1}, {0, 4}};
  EXPECT_TRUE(ValidatePolygon(concave, 0).ok());
}

TEST(ValidatePolygonTest, RejectsTooFewVertices) {
  auto error = ValidatePolygon({{0, 0}, {1, 0}}, 3);
  ASSERT_FALSE(error.ok());
  EXPECT_NE(error.message().find("crater 3"), std::string::npos);
  EXPECT_NE(error.message().find("at least 3"), std::string::npos);
}

TEST(ValidatePolygonTest, RejectsNonFiniteWithFullPrecision) {
  Ring ring = kSquare;
  ring[2].y = std::numeric_limits<double>::quiet_NaN();
  auto error = ValidatePolygon(ring, 1);
  ASSERT_FALSE(error.ok());
  EXPECT_NE(error.message().find("vertex 2 is not finite"), std::string::npos) << error.message();
  ring[2].y = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ValidatePolygon(ring, 1).ok());
}

TEST(ValidatePolygonTest, RejectsZeroLengthEdgeAndZeroArea) {
  EXPECT_FALSE(ValidatePolygon({{0, 0}, {1, 0}, {1, 0}, {0, 1}}, 0).ok());
  // All vertices on one line: the closing edge runs back over the others.
  auto error = ValidatePolygon({{0, 0}, {1, 1}, {2, 2}}, 0);
  ASSERT_FALSE(error.ok());
  EXPECT_NE(error.message().find("crater 0 is self-intersecting"), std::string::npos) << error.message();
}

TEST(ValidatePolygonTest, NamesTheCrossingEdgesOfABowtie) {
  const Ring bowtie = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  auto error = ValidatePolygon(bowtie, 7);
  ASSERT_FALSE(error.ok());
  EXPECT_NE(error.message().find("crater 7 is self-intersecting"), std::string::npos) << error.message();
  EXPECT_NE(error.message().find("edge 0 (0, 0)-(2, 2)"), std::string::npos) << error.message();
  EXPECT_NE(error.message().find("edge 2 (2, 0)-(0, 2)"), std::string::npos) << error.message();
}

TEST(ValidatePolygonTest, RejectsTouchingAndFoldedBoundaries) {
  // Vertex 4 touches edge 1's interior.
  EXPECT_FALSE(ValidatePolygon({{0, 0}, {4, 0}, {4, 4}, {2, 4}, {4, 2}, {0, 4}}, 0).ok());
  // A spike folding back along itself.
  EXPECT_FALSE(ValidatePolygon({{0, 0}, {4, 0}, {6, 0}, {4, 0.0 + 0}, {4, 4}}, 0).ok());
}

TEST(PolygonMeasuresTest, AreaContainmentDistance) {
  EXPECT_DOUBLE_EQ(SignedArea(kSquare), 1.0);
  EXPECT_TRUE(RingContains(kSquare, {0.5, 0.5}));
  EXPECT_FALSE(RingContains(kSquare, {1.5, 0.5}));
  EXPECT_DOUBLE_EQ(DistanceToPolygon(kSquare, {3, 0.5}), 2.0);
  EXPECT_DOUBLE_EQ(DistanceToPolygon(kSquare, {0.5, 0.5}), 0.0);
  EXPECT_DOUBLE_EQ(SegmentDistanceToPolygon(kSquare, {2, -1}, {2, 3}), 1.0);
  EXPECT_DOUBLE_EQ(SegmentDistanceToPolygon(kSquare, {-1, 0.5}, {3, 0.5}), 0.0);
}

}  // namespace
}  // namespace cairn::geometry
