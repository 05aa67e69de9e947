#include "semex/eval/segmentation_eval.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace semex::eval {
namespace {

// A label image of `width` x `height` pixels filled by rectangles [x0, x1) x [y0, y1).
struct Picture {
  int width, height;
  std::vector<int> labels;
  Picture(int w, int h) : width(w), height(h), labels(static_cast<size_t>(w) * static_cast<size_t>(h), 0) {}
  Picture& Fill(int x0, int y0, int x1, int y1, int label) {
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) labels[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)] = label;
    }
    return *this;
  }
};

double Choose2(double n) { return n * (n - 1) / 2; }

// Rooms of 10 x 10 = 100 pixels (n) side by side, the ipa size filter off.
constexpr double kN = 100;
const SegmentationEvalConfig kAll{0};

Picture ThreeRooms() { return Picture(30, 10).Fill(0, 0, 10, 10, 1).Fill(10, 0, 20, 10, 2).Fill(20, 0, 30, 10, 3); }

TEST(SegmentationEval, AnIdenticalSegmentationScoresOneEverywhere) {
  const Picture gt = Picture(40, 10).Fill(0, 0, 10, 10, 5).Fill(10, 0, 30, 10, 9).Fill(30, 0, 40, 6, 2);
  const Picture seg = Picture(40, 10).Fill(0, 0, 10, 10, 70).Fill(10, 0, 30, 10, 1).Fill(30, 0, 40, 6, 300);  // other label values
  const SegmentationScore s = ScoreSegmentation(seg.labels, gt.labels, kAll);
  EXPECT_EQ(s.rooms, 3);
  EXPECT_EQ(s.segments, 3);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  EXPECT_DOUBLE_EQ(s.recall_area, 1.0);
  EXPECT_DOUBLE_EQ(s.precision_area, 1.0);
  EXPECT_DOUBLE_EQ(s.mcc_zone, 1.0);
  EXPECT_DOUBLE_EQ(s.mcc_zone_rooms, 1.0);
  EXPECT_DOUBLE_EQ(s.mcc_pair, 1.0);
  EXPECT_EQ(s.cells, 360);
}

TEST(SegmentationEval, OneRoomFoundWholeIsPerfectThoughItsMccIsZeroOverZero) {
  const Picture gt = Picture(10, 10).Fill(0, 0, 10, 10, 1);
  const SegmentationScore s = ScoreSegmentation(gt.labels, gt.labels, kAll);
  EXPECT_DOUBLE_EQ(s.mcc_pair, 1.0);  // no pair in different rooms: TN = FP = 0
  EXPECT_DOUBLE_EQ(s.mcc_zone, 1.0);
}

TEST(SegmentationEval, MergingTwoEqualRoomsHalvesPrecision) {
  const Picture gt = Picture(20, 10).Fill(0, 0, 10, 10, 1).Fill(10, 0, 20, 10, 2);
  const Picture seg = Picture(20, 10).Fill(0, 0, 20, 10, 1);
  const SegmentationScore s = ScoreSegmentation(seg.labels, gt.labels, kAll);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);     // each room lies wholly in the one segment
  EXPECT_DOUBLE_EQ(s.precision, 0.5);  // the segment's best room is half of it
  // Every pair is "same segment": no negatives predicted, the MCC is 0/0 and not perfect.
  EXPECT_DOUBLE_EQ(s.mcc_pair, 0.0);
  // The segment is matched to room 1 (a tie, the lower room): room 2 is all wrong.
  EXPECT_DOUBLE_EQ(s.mcc_zone, 0.0);
}

TEST(SegmentationEval, MergingTwoOfThreeRoomsByHand) {
  const Picture seg = Picture(30, 10).Fill(0, 0, 20, 10, 1).Fill(20, 0, 30, 10, 2);
  const SegmentationScore s = ScoreSegmentation(seg.labels, ThreeRooms().labels, kAll);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, (0.5 + 1.0) / 2);
  EXPECT_DOUBLE_EQ(s.precision_area, 2 * kN / (3 * kN));
  // Pairs: TP = 3 C(n,2) (inside each room), FP = n^2 (across rooms 1 and 2), FN = 0.
  const double tp = 3 * Choose2(kN), fp = kN * kN, tn = Choose2(3 * kN) - tp - fp;
  EXPECT_NEAR(s.mcc_pair, tp * tn / std::sqrt((tp + fp) * tp * (tn + fp) * tn), 1e-12);
  EXPECT_NEAR(s.mcc_pair, 0.6312, 1e-4);
  // Zones: room 1 and 2 predicted room 1, room 3 right. Classes (none, 1, 2, 3): truth
  // (0, n, n, n), predicted (0, 2n, 0, n), 2n correct of 3n: (2n*3n - 3n^2) / sqrt((9-5)(9-3)) n^2.
  EXPECT_NEAR(s.mcc_zone, 3 / std::sqrt(24.0), 1e-12);
  // One-vs-rest: room 1 TP n FP n TN n -> 1/2; room 2 nothing predicted -> 0; room 3 -> 1.
  EXPECT_NEAR(s.mcc_zone_rooms, 0.5, 1e-12);
}

TEST(SegmentationEval, SplittingARoomInHalfHalvesItsRecall) {
  const Picture gt = Picture(30, 10).Fill(0, 0, 20, 10, 1).Fill(20, 0, 30, 10, 2);
  const Picture seg = ThreeRooms();  // room 1 cut at x = 10
  const SegmentationScore s = ScoreSegmentation(seg.labels, gt.labels, kAll);
  EXPECT_DOUBLE_EQ(s.recall, (0.5 + 1.0) / 2);
  EXPECT_DOUBLE_EQ(s.recall_area, 2 * kN / (3 * kN));
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  // The merge's mirror image: FP and FN swap, the MCC is symmetric in them.
  const double tp = 3 * Choose2(kN), fn = kN * kN, tn = Choose2(3 * kN) - tp - fn;
  EXPECT_NEAR(s.mcc_pair, tp * tn / std::sqrt(tp * (tp + fn) * tn * (tn + fn)), 1e-12);
  // Both halves match room 1: every cell's matched room is right.
  EXPECT_DOUBLE_EQ(s.mcc_zone, 1.0);
}

TEST(SegmentationEval, AnEmptySegmentationScoresZero) {
  const Picture seg(30, 10);
  const SegmentationScore s = ScoreSegmentation(seg.labels, ThreeRooms().labels, kAll);
  EXPECT_EQ(s.segments, 0);
  EXPECT_DOUBLE_EQ(s.recall, 0.0);
  EXPECT_DOUBLE_EQ(s.precision, 0.0);
  EXPECT_DOUBLE_EQ(s.mcc_zone, 0.0);
  EXPECT_DOUBLE_EQ(s.mcc_pair, 0.0);
  EXPECT_EQ(s.room_cells_without_segment, 300);
}

TEST(SegmentationEval, CellsInOnlyOneOfTheTwoCountAgainstIt) {
  // The segment covers room 1 and spills 20 cells into a wall (no room); room 2's last
  // column has no segment.
  const Picture gt = Picture(22, 10).Fill(0, 0, 10, 10, 1).Fill(12, 0, 22, 10, 2);
  const Picture seg = Picture(22, 10).Fill(0, 0, 12, 10, 1).Fill(12, 0, 21, 10, 2);
  const SegmentationScore s = ScoreSegmentation(seg.labels, gt.labels, kAll);
  EXPECT_EQ(s.cells, 220);
  EXPECT_EQ(s.segment_cells_outside_rooms, 20);
  EXPECT_EQ(s.room_cells_without_segment, 10);
  EXPECT_DOUBLE_EQ(s.recall, (1.0 + 0.9) / 2);
  EXPECT_DOUBLE_EQ(s.precision, (100.0 / 120.0 + 1.0) / 2);
  EXPECT_LT(s.mcc_pair, 1.0);
  EXPECT_LT(s.mcc_zone, 1.0);
}

TEST(SegmentationEval, RegionsBelowTheIpaSizeAreIgnored) {
  // A 10 x 10 room (100 pixels) is at the ipa limit (more than 100 kept): dropped.
  const Picture gt = Picture(21, 10).Fill(0, 0, 10, 10, 1).Fill(10, 0, 21, 10, 2);
  const SegmentationScore s = ScoreSegmentation(gt.labels, gt.labels);
  EXPECT_EQ(s.rooms, 1);
  EXPECT_EQ(s.segments, 1);
  EXPECT_EQ(s.cells, 110);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
}

// The pair MCC from the contingency table equals counting every pair of cells.
TEST(SegmentationEval, PairMccMatchesEnumeratingThePairs) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 7, h = 5;
    Picture gt(w, h), seg(w, h);
    std::uniform_int_distribution<int> room(0, 3), segment(0, 4);
    for (size_t p = 0; p < gt.labels.size(); ++p) {
      gt.labels[p] = room(rng);
      seg.labels[p] = segment(rng) * 10;
    }
    gt.labels[0] = 1;  // at least one room
    double tp = 0, fp = 0, fn = 0, tn = 0;
    std::vector<size_t> scored;
    for (size_t p = 0; p < gt.labels.size(); ++p) {
      if (gt.labels[p] != 0 || seg.labels[p] != 0) scored.push_back(p);
    }
    for (size_t a = 0; a < scored.size(); ++a) {
      for (size_t b = a + 1; b < scored.size(); ++b) {
        const size_t p = scored[a], q = scored[b];
        const bool same_room = gt.labels[p] != 0 && gt.labels[p] == gt.labels[q];
        const bool same_segment = seg.labels[p] != 0 && seg.labels[p] == seg.labels[q];
        tp += same_room && same_segment;
        fp += !same_room && same_segment;
        fn += same_room && !same_segment;
        tn += !same_room && !same_segment;
      }
    }
    const double expected = (tp * tn - fp * fn) / std::sqrt((tp + fp) * (tp + fn) * (tn + fp) * (tn + fn));
    const SegmentationScore s = ScoreSegmentation(seg.labels, gt.labels, kAll);
    EXPECT_NEAR(s.mcc_pair, expected, 1e-12) << "trial " << trial;
    EXPECT_EQ(s.cells, static_cast<std::int64_t>(scored.size()));
  }
}

TEST(SegmentationEval, MccOfAConfusionMatrix) {
  EXPECT_NEAR(Mcc(90, 10, 10, 90), 0.8, 1e-12);
  EXPECT_NEAR(Mcc(0, 50, 50, 0), -1.0, 1e-12);
  EXPECT_DOUBLE_EQ(Mcc(10, 0, 0, 0), 1.0);  // 0/0, perfect
  EXPECT_DOUBLE_EQ(Mcc(10, 5, 0, 0), 0.0);  // 0/0, not perfect
}

TEST(SegmentationEval, RefusesDifferentSizesAndAGroundTruthWithoutRooms) {
  EXPECT_THROW(ScoreSegmentation(std::vector<int>(10, 1), std::vector<int>(12, 1), kAll), std::invalid_argument);
  EXPECT_THROW(ScoreSegmentation(std::vector<int>(10, 1), std::vector<int>(10, 0), kAll), std::invalid_argument);
  EXPECT_THROW(ScoreSegmentation(std::vector<int>(50, 1), std::vector<int>(50, 1)), std::invalid_argument);  // below 101 pixels
}

}  // namespace
}  // namespace semex::eval
