#pragma once
// PNG reading and writing for robot images and depth (16-bit PNG in millimetres), atomic.

#include <string>

#include "semex/robot/sensor_data.hpp"

namespace semex::io {

void WritePng(const std::string& path, const robot::Image& image);
/// Depth as a 16-bit PNG in millimetres (0 = no reading), as ROS depth images do.
void WriteDepthPng(const std::string& path, const robot::DepthImage& depth);
/// Reads any image OpenCV can decode as RGB; throws semex::Error naming the file.
robot::Image ReadImage(const std::string& path);
/// Encodes an image as PNG bytes.
std::string EncodePng(const robot::Image& image);
/// Bytes as base64 (RFC 4648, with padding): images inlined in HTML and SVG as data URIs.
std::string Base64(const std::string& bytes);

}  // namespace semex::io
