#include "semex/io/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace semex::io {
namespace {

TEST(NiceTicks, RoundStepsOverTheRangeAndOneTickForADegenerateOne) {
  EXPECT_EQ(NiceTicks(0, 10, 5, false), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(NiceTicks(1, 1000, 3, true), (std::vector<double>{1, 10, 100, 1000}));
  // No range, or none a log axis can show: one tick, never a loop without end.
  EXPECT_EQ(NiceTicks(3, 3, 5, false).size(), 1u);
  EXPECT_EQ(NiceTicks(0, 1, 5, true).size(), 1u);
  EXPECT_EQ(NiceTicks(-std::numeric_limits<double>::infinity(), 1, 5, false).size(), 1u);
  EXPECT_EQ(NiceTicks(0, std::nan(""), 5, false).size(), 1u);
}

// A bench whose runs all failed (or none has finished) plots nothing: an empty frame, on log
// axes too.
TEST(SvgPlot, NothingToPlotIsAnEmptyFrame) {
  PlotSpec spec;
  spec.title = "comparisons";
  spec.log_x = spec.log_y = true;
  spec.series.push_back({"none", {{std::nan(""), 1.0}, {0.0, 0.0}}, true, ""});
  const std::string svg = SvgPlot(spec);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("comparisons"), std::string::npos);
  spec.log_x = spec.log_y = false;
  EXPECT_EQ(SvgPlot(spec).rfind("<svg", 0), 0u);
}

}  // namespace
}  // namespace semex::io
