// The order of v2's pending work inside a construct: FirstOfTour (a short open tour over the
// work, ending near a way out) and KeepCommitted (the work driven to stays the goal).
#include <gtest/gtest.h>

#include <limits>

#include "semex/explore/internal/v2_policy.hpp"

namespace semex::explore::internal {
namespace {

Work At(double x, double y, WorkKind kind = WorkKind::kFrontier, size_t track = 0) { return {kind, Eigen::Vector2d(x, y), track}; }

TEST(FirstOfTour, NoReachableWorkIsNone) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(FirstOfTour({}, {}), -1);
  EXPECT_EQ(FirstOfTour({At(1, 0)}, {inf}), -1);
}

TEST(FirstOfTour, TheNearerEndOfARowFirst) {
  // The robot at the origin, work in a row at x = 1, 2, 3 and 6: the tour starts at the near
  // end and sweeps.
  const std::vector<Work> row = {At(2, 0), At(6, 0), At(1, 0), At(3, 0)};
  EXPECT_EQ(FirstOfTour(row, {2.0, 6.0, 1.0, 3.0}), 2);
  // Unreachable work is left out.
  EXPECT_EQ(FirstOfTour(row, {2.0, 6.0, std::numeric_limits<double>::infinity(), 3.0}), 0);
}

TEST(FirstOfTour, EndsNearAWayOut) {
  // Work 2 m either side of the robot, the only way out 10 m to the east: west first, so the
  // tour ends in the east beside the exit (2 + 4 + 8 m instead of 2 + 4 + 12 m).
  const std::vector<Work> two = {At(2, 0), At(-2, 0)};
  EXPECT_EQ(FirstOfTour(two, {2.0, 2.0}, {Eigen::Vector2d(10, 0)}, {10.0}), 1);
  // The way out in the west: east first.
  EXPECT_EQ(FirstOfTour(two, {2.0, 2.0}, {Eigen::Vector2d(-10, 0)}, {10.0}), 0);
}

TEST(KeepCommitted, TheWorkDrivenToStaysUnlessAnotherIsMuchNearer) {
  const std::vector<Work> work = {At(5, 0), At(-4, 0, WorkKind::kVerify, 7), At(0, 3)};
  const std::vector<double> from = {5.0, 4.0, 3.0};
  // Nothing committed: the tour's choice.
  EXPECT_EQ(KeepCommitted(work, from, 2, std::nullopt, 1.0, 2.0), 2);
  // The gap of track 7 was being driven to, 1 m farther than the tour's first: kept.
  EXPECT_EQ(KeepCommitted(work, from, 2, At(-9, 9, WorkKind::kVerify, 7), 1.0, 2.0), 1);
  // A frontier whose goal moved 0.5 m (the robot saw more of it): kept, 2 m farther.
  EXPECT_EQ(KeepCommitted(work, from, 2, At(5.5, 0), 1.0, 2.0), 0);
  // ...but not with a margin of 1 m, nor once its goal moved more than same_frontier_m.
  EXPECT_EQ(KeepCommitted(work, from, 2, At(5.5, 0), 1.0, 1.0), 2);
  EXPECT_EQ(KeepCommitted(work, from, 2, At(6.5, 0), 1.0, 2.0), 2);
  // Done (not among the work any more), or unreachable now: the tour's choice.
  EXPECT_EQ(KeepCommitted(work, from, 2, At(0, 0, WorkKind::kLoopCheck, 7), 1.0, 2.0), 2);
  EXPECT_EQ(KeepCommitted(work, {5.0, std::numeric_limits<double>::infinity(), 3.0}, 2, At(-9, 9, WorkKind::kVerify, 7), 1.0, 2.0), 2);
  // No work at all.
  EXPECT_EQ(KeepCommitted({}, {}, -1, At(5, 0), 1.0, 2.0), -1);
}

}  // namespace
}  // namespace semex::explore::internal
