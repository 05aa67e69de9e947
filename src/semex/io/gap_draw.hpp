#pragma once
// The overlay picture of one scan's gap identification, like the paper's Fig. 1(b): points,
// clusters, segments coloured by slope group, candidate connecting segments, visibility
// samples (black where visible, red where they failed) and accepted gaps (thick green).

#include "semex/perception/gaps.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::io {

struct GapDrawOptions {
  int size_px = 800;        ///< square picture side [px]
  double view_range_m = 0;  ///< half-width of the view [m]; 0 = fit the points
  std::string title;
};

robot::Image DrawGapDetection(const perception::GapDetection& detection, const GapDrawOptions& options = {});

}  // namespace semex::io
