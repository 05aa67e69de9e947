#include "semex/eval/gap_eval.hpp"

#include <gtest/gtest.h>

#include "semex/world/load.hpp"

namespace semex::eval {
namespace {

// Table II on the paper's floor: every door of every construct, in every run.
TEST(GapEval, PaperFloorDetectsEveryDoorInEveryRun) {
  const world::World w = world::LoadWorld("paper-floor");
  GapEvalConfig c;
  c.runs = 5;
  c.gaps.min_depth_behind_m = 0.0;  // the paper's detector (Table II), no depth check behind openings
  const GapEvalReport r = EvaluateGaps(w, c);
  ASSERT_EQ(r.constructs.size(), 3u);
  for (const ConstructGapResult& k : r.constructs) {
    EXPECT_EQ(k.runs, 5);
    EXPECT_EQ(k.true_trs, 2) << k.name;
    EXPECT_EQ(k.detected, 2) << k.name;
    EXPECT_EQ(k.detections, 10) << k.name;
  }
  EXPECT_DOUBLE_EQ(r.recall, 1.0);
  EXPECT_EQ(r.collisions, 0);
  // The labs' furniture makes false gaps (for image verification); the corridor has none.
  int lab_false = 0;
  for (const ConstructGapResult& k : r.constructs) {
    if (k.label == "lab") lab_false += k.false_gaps;
    if (k.label == "corridor") {
      EXPECT_EQ(k.false_gaps, 0);
    }
  }
  EXPECT_GT(lab_false, 0);
  // The default detector's depth check (docs/gaps.md, 6b) drops the furniture's false gaps
  // and keeps every door.
  GapEvalConfig d;
  d.runs = 2;
  const GapEvalReport deep = EvaluateGaps(w, d);
  EXPECT_DOUBLE_EQ(deep.recall, 1.0);
  for (const ConstructGapResult& k : deep.constructs) EXPECT_EQ(k.false_gaps, 0) << k.name;
}

}  // namespace
}  // namespace semex::eval
