#include "semex/io/image_io.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "semex/base/error.hpp"
#include "semex/io/files.hpp"
#include "semex/io/cv_convert.hpp"

namespace semex::io {

std::string EncodePng(const robot::Image& image) {
  if (image.empty()) throw std::invalid_argument("EncodePng: empty image");
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> buf;
  cv::imencode(".png", bgr, buf);
  return std::string(buf.begin(), buf.end());
}

void WritePng(const std::string& path, const robot::Image& image) { WriteFileAtomic(path, EncodePng(image)); }

void WriteDepthPng(const std::string& path, const robot::DepthImage& depth) {
  cv::Mat mm(depth.height, depth.width, CV_16U);
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const float d = depth.depth_m[static_cast<size_t>(v * depth.width + u)];
      mm.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::clamp(std::lround(d * 1000.0), 0L, 65535L));
    }
  }
  std::vector<std::uint8_t> buf;
  cv::imencode(".png", mm, buf);
  WriteFileAtomic(path, std::string(buf.begin(), buf.end()));
}

robot::Image ReadImage(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path, "", "no such file");
  cv::Mat bgr;
  try {
    bgr = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw Error(path, "", std::string("cannot decode image: ") + e.what());
  }
  if (bgr.empty()) throw Error(path, "", "cannot decode image (empty, truncated or not an image)");
  return ImageFromBgr(bgr);
}

std::string Base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) | static_cast<unsigned char>(in[i + 2]);
    out += t[(v >> 18) & 63], out += t[(v >> 12) & 63], out += t[(v >> 6) & 63], out += t[v & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned v = static_cast<unsigned char>(in[i]) << 16;
    out += t[(v >> 18) & 63], out += t[(v >> 12) & 63], out += "==";
  } else if (i + 2 == in.size()) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8);
    out += t[(v >> 18) & 63], out += t[(v >> 12) & 63], out += t[(v >> 6) & 63], out += '=';
  }
  return out;
}

}  // namespace semex::io
