#include "semex/geometry/segment2.hpp"

#include <gtest/gtest.h>

namespace semex {
namespace {

TEST(Segment2, DistanceToSegmentClampsToEndpoints) {
  const Segment2 s{{0, 0}, {2, 0}};
  EXPECT_NEAR(DistanceToSegment({1, 1}, s), 1.0, 1e-12);
  EXPECT_NEAR(DistanceToSegment({3, 0}, s), 1.0, 1e-12);
  EXPECT_NEAR(DistanceToSegment({-3, 4}, s), 5.0, 1e-12);
}

TEST(Segment2, RayHitsSegmentAtExpectedDistance) {
  const Segment2 s{{2, -1}, {2, 1}};
  const auto t = RaySegmentIntersection({0, 0}, {1, 0}, s);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 2.0, 1e-12);
  EXPECT_FALSE(RaySegmentIntersection({0, 0}, {-1, 0}, s).has_value());
  EXPECT_FALSE(RaySegmentIntersection({0, 0}, {1, 1}, s).has_value());  // passes above the end
}

TEST(Segment2, PolygonAreaAndContainment) {
  const Polygon2 square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_NEAR(PolygonArea(square), 4.0, 1e-12);
  EXPECT_TRUE(PointInPolygon({1, 1}, square));
  EXPECT_FALSE(PointInPolygon({3, 1}, square));
  const Polygon2 l_shape{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_FALSE(PointInPolygon({1.5, 1.5}, l_shape));
  EXPECT_TRUE(PointInPolygon({0.5, 1.5}, l_shape));
}

TEST(Segment2, NormalPointsLeft) {
  const Segment2 s{{0, 0}, {1, 0}};
  EXPECT_NEAR(s.Normal().y(), 1.0, 1e-12);
}

TEST(Segment2, SplitPolylineEndsAPieceOnceItIsLongEnough) {
  // 1.2 m east in three 0.4 m steps, then 0.5 m north in one: a piece ends at the step that
  // brings it to 0.5 m or more.
  const std::vector<std::vector<Eigen::Vector2d>> pieces = SplitPolyline({{0, 0}, {1.2, 0}, {1.2, 0.5}}, 0.5);
  ASSERT_EQ(pieces.size(), 2u);
  ASSERT_EQ(pieces[0].size(), 2u);
  EXPECT_TRUE(pieces[0][0].isApprox(Eigen::Vector2d(0.4, 0)));
  EXPECT_TRUE(pieces[0][1].isApprox(Eigen::Vector2d(0.8, 0)));
  ASSERT_EQ(pieces[1].size(), 2u);
  EXPECT_TRUE(pieces[1][0].isApprox(Eigen::Vector2d(1.2, 0)));
  EXPECT_TRUE(pieces[1][1].isApprox(Eigen::Vector2d(1.2, 0.5)));
  // A short path is one piece ending at its end; a single point is no motion.
  const auto one = SplitPolyline({{0, 0}, {0.3, 0}}, 0.5);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_TRUE(one[0].back().isApprox(Eigen::Vector2d(0.3, 0)));
  EXPECT_TRUE(SplitPolyline({{0, 0}}, 0.5).empty());
}

}  // namespace
}  // namespace semex
