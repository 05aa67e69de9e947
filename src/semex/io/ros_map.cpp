#include "semex/io/ros_map.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vector>

#include "semex/base/error.hpp"
#include "semex/io/files.hpp"

namespace semex::io {

std::string RosMapYaml(const grid::OccupancyGrid& g, const std::string& image_name) {
  std::ostringstream os;
  os.precision(10);
  os << "image: " << image_name << "\n"
     << "mode: trinary\n"
     << "resolution: " << g.resolution() << "\n"
     << "origin: [" << g.origin().x() << ", " << g.origin().y() << ", 0]\n"
     << "negate: 0\n"
     << "occupied_thresh: 0.65\n"
     << "free_thresh: 0.196\n";
  return os.str();
}

void WriteRosMap(const grid::OccupancyGrid& g, const std::string& yaml_path) {
  if (g.width() <= 0 || g.height() <= 0) throw Error(yaml_path, "", "the grid to write is empty");
  cv::Mat img(g.height(), g.width(), CV_8U);
  for (int iy = 0; iy < g.height(); ++iy) {
    auto* row = img.ptr<std::uint8_t>(g.height() - 1 - iy);  // the image's first row is the map's top
    for (int ix = 0; ix < g.width(); ++ix) {
      const grid::Cell c = g.at(ix, iy);
      row[ix] = c == grid::Cell::kOccupied ? 0 : (c == grid::Cell::kFree ? 254 : 205);
    }
  }
  std::vector<std::uint8_t> buf;
  const std::filesystem::path pgm = std::filesystem::path(yaml_path).replace_extension(".pgm");
  if (!cv::imencode(".pgm", img, buf)) throw Error(pgm.string(), "", "cannot encode the map image");
  WriteFileAtomic(pgm.string(), std::string(buf.begin(), buf.end()));
  WriteFileAtomic(yaml_path, RosMapYaml(g, pgm.filename().string()));
}

}  // namespace semex::io
