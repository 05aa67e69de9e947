#include "semex/io/gap_draw.hpp"

#include <algorithm>
#include <cmath>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "semex/geometry/random.hpp"

namespace semex::io {

robot::Image DrawGapDetection(const perception::GapDetection& det, const GapDrawOptions& options) {
  const int S = options.size_px;
  double half = options.view_range_m;
  if (half <= 0) {
    // Fit the nearer 90 % of the points (a few far returns would shrink everything else).
    std::vector<double> extent;
    for (const Eigen::Vector2d& p : det.points) extent.push_back(p.cwiseAbs().maxCoeff());
    half = 2.0;
    if (!extent.empty()) {
      std::nth_element(extent.begin(), extent.begin() + static_cast<long>(extent.size() * 9 / 10), extent.end());
      half = std::clamp(1.1 * extent[extent.size() * 9 / 10], 2.0, 30.0);
    }
  }
  cv::Mat img(S, S, CV_8UC3, cv::Scalar(255, 255, 255));
  // Robot frame: x forward drawn upwards, y left drawn to the left.
  const double scale = 0.5 * S / half;
  auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(0.5 * S - p.y() * scale), static_cast<int>(0.5 * S - p.x() * scale));
  };
  for (int r = 1; r <= static_cast<int>(half); ++r) {
    cv::circle(img, px({0, 0}), static_cast<int>(r * scale), cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
  }
  cv::circle(img, px({0, 0}), std::max(3, static_cast<int>(0.25 * scale)), cv::Scalar(120, 120, 120), 2, cv::LINE_AA);
  cv::line(img, px({0, 0}), px({0.5, 0}), cv::Scalar(120, 120, 120), 2, cv::LINE_AA);
  for (size_t i = 0; i < det.points.size(); ++i) {
    const int c = det.cluster_of_point.empty() ? -1 : det.cluster_of_point[i];
    const cv::Scalar col = c < 0 ? cv::Scalar(200, 200, 200) : (c % 2 == 0 ? cv::Scalar(90, 90, 90) : cv::Scalar(150, 150, 150));
    cv::circle(img, px(det.points[i]), 2, col, cv::FILLED);
  }
  for (const perception::LineSegment& s : det.segments) {
    Rng rng(MixSeed(77, static_cast<std::uint64_t>(s.group)));
    const cv::Scalar col(rng.UniformInt(30, 230), rng.UniformInt(30, 230), rng.UniformInt(30, 230));
    cv::line(img, px(s.segment.a), px(s.segment.b), col, 3, cv::LINE_AA);
  }
  for (const perception::GapCandidate& c : det.candidates) {
    const cv::Scalar col = c.width_ok ? cv::Scalar(220, 120, 0) : cv::Scalar(230, 190, 150);
    cv::line(img, px(c.segment.a), px(c.segment.b), col, 1, cv::LINE_AA);
    for (size_t k = 0; k < c.samples.size(); ++k) {
      cv::circle(img, px(c.samples[k]), 2, c.sample_visible[k] ? cv::Scalar(0, 0, 0) : cv::Scalar(0, 0, 230), cv::FILLED);
    }
    for (const Eigen::Vector2d& q : c.skipped) cv::circle(img, px(q), 1, cv::Scalar(170, 170, 170), cv::FILLED);
  }
  for (const perception::GapCandidate& c : det.candidates) {
    // Accepted: green; visible but too shallow behind (min_depth_behind_m): brown.
    if (c.width_ok && c.visible) {
      cv::line(img, px(c.segment.a), px(c.segment.b), c.deep ? cv::Scalar(0, 170, 0) : cv::Scalar(40, 90, 150), 6, cv::LINE_AA);
    }
  }
  cv::putText(img, options.title, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const std::string legend = std::to_string(det.points.size()) +
                             " points, " + std::to_string(det.clusters) + " clusters, " + std::to_string(det.segments.size()) +
                             " segments, " + std::to_string(det.groups) + " groups, " + std::to_string(det.candidates.size()) +
                             " candidates, " + std::to_string(det.gaps.size()) + " gaps";
  cv::putText(img, legend, cv::Point(8, 40), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, "green: gap  brown: too shallow behind  blue: candidate  black/red: visibility samples ok/failed", cv::Point(8, S - 10),
              cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  cv::Mat rgb;
  cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);
  robot::Image out;
  out.width = S;
  out.height = S;
  out.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  return out;
}

}  // namespace semex::io
