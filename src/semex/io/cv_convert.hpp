#pragma once
// OpenCV <-> robot::Image conversion for the io module's drawings and codecs (internal).

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "semex/robot/sensor_data.hpp"

namespace semex::io {

/// A BGR picture (CV_8UC3) as an RGB robot::Image.
inline robot::Image ImageFromBgr(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  robot::Image out;
  out.width = rgb.cols;
  out.height = rgb.rows;
  out.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  return out;
}

}  // namespace semex::io
