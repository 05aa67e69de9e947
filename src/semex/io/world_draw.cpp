#include "semex/io/world_draw.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

#include "semex/geometry/random.hpp"
#include "semex/io/cv_convert.hpp"

namespace semex::io {

namespace {
const std::map<std::string, std::array<std::uint8_t, 3>> kLabelColours = {
      {"lab", {{120, 170, 230}}},      {"office", {{150, 200, 150}}},   {"room", {{150, 190, 230}}},
      {"corridor", {{240, 200, 120}}}, {"hall", {{240, 170, 100}}},     {"kitchen", {{230, 150, 150}}},
      {"bedroom", {{190, 160, 220}}},  {"living_room", {{150, 220, 210}}}, {"bathroom", {{170, 220, 240}}}};
}  // namespace

void LabelColour(const std::string& label, std::uint8_t rgb[3]) {
  const auto it = kLabelColours.find(label);
  if (it != kLabelColours.end()) {
    std::copy(it->second.begin(), it->second.end(), rgb);
    return;
  }
  std::uint64_t h = 1469598103934665603ULL;
  for (const char c : label) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  Rng rng(h);
  for (int k = 0; k < 3; ++k) rgb[k] = static_cast<std::uint8_t>(rng.UniformInt(120, 235));
}

robot::Image DrawWorld(const world::World& world, const WorldDrawOptions& options) {
  const grid::OccupancyGrid& g = world.grid;
  const double scale = std::min(4.0, static_cast<double>(options.max_side_px) / std::max(g.width(), g.height()));
  const int legend_h = options.legend ? 28 : 0;
  const int W = std::max(1, static_cast<int>(g.width() * scale)), H = std::max(1, static_cast<int>(g.height() * scale));
  // Base picture at grid resolution, row 0 = top = largest y.
  cv::Mat base(g.height(), g.width(), CV_8UC3);
  std::map<int, std::array<std::uint8_t, 3>> colours;
  for (const world::Region& r : world.regions) {
    std::array<std::uint8_t, 3> c{};
    LabelColour(r.label, c.data());
    colours[r.id] = c;
  }
  for (int iy = 0; iy < g.height(); ++iy) {
    cv::Vec3b* row = base.ptr<cv::Vec3b>(g.height() - 1 - iy);
    for (int ix = 0; ix < g.width(); ++ix) {
      const grid::Cell c = g.at(ix, iy);
      cv::Vec3b px(255, 255, 255);
      if (c == grid::Cell::kOccupied) px = cv::Vec3b(20, 20, 20);
      else if (c == grid::Cell::kUnknown) px = cv::Vec3b(150, 150, 150);
      else {
        const int r = world.RegionAtCell(ix, iy);
        const auto it = colours.find(r);
        if (it != colours.end()) px = cv::Vec3b(it->second[2], it->second[1], it->second[0]);
      }
      if (world.furniture_ids[g.Index(ix, iy)] != 0) px = cv::Vec3b(60, 100, 150);
      row[ix] = px;
    }
  }
  cv::Mat big;
  cv::resize(base, big, cv::Size(W, H), 0, 0, cv::INTER_NEAREST);
  cv::Mat canvas(H + legend_h, W, CV_8UC3, cv::Scalar(255, 255, 255));
  big.copyTo(canvas(cv::Rect(0, 0, W, H)));
  auto to_px = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d q = (p - g.origin()) / g.resolution();
    return cv::Point(static_cast<int>(q.x() * scale), static_cast<int>((g.height() - q.y()) * scale));
  };
  const double font = std::clamp(scale * 0.12, 0.3, 0.6);
  for (const world::Door& d : world.doors) {
    cv::line(canvas, to_px(d.segment.a), to_px(d.segment.b), cv::Scalar(0, 0, 230), std::max(2, static_cast<int>(scale)));
    if (options.names) {
      cv::putText(canvas, d.name, to_px(d.segment.Midpoint()) + cv::Point(3, -3), cv::FONT_HERSHEY_SIMPLEX, font,
                  cv::Scalar(0, 0, 180), 1, cv::LINE_AA);
    }
  }
  if (options.names && world.regions.size() <= 80) {
    for (const world::Region& r : world.regions) {
      // Label at the region's most interior cell.
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      int n = 0;
      for (int iy = 0; iy < g.height(); iy += 2) {
        for (int ix = 0; ix < g.width(); ix += 2) {
          if (world.RegionAtCell(ix, iy) == r.id) {
            sum += g.CellCenter(ix, iy);
            ++n;
          }
        }
      }
      if (n == 0) continue;
      Eigen::Vector2d c = sum / n;
      if (world.RegionAt(c) != r.id) {
        // Concave region: use a cell of the region nearest the centroid.
        double best = 1e18;
        for (int iy = 0; iy < g.height(); iy += 2) {
          for (int ix = 0; ix < g.width(); ix += 2) {
            if (world.RegionAtCell(ix, iy) != r.id) continue;
            const double dd = (g.CellCenter(ix, iy) - sum / n).squaredNorm();
            if (dd < best) { best = dd; c = g.CellCenter(ix, iy); }
          }
        }
      }
      cv::putText(canvas, r.name, to_px(c), cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    }
  }
  if (options.legend) {
    std::map<std::string, int> labels;
    for (const world::Region& r : world.regions) ++labels[r.label];
    int x = 6;
    const std::string title = world.name + "  " + std::to_string(world.regions.size()) + " regions, " +
                              std::to_string(world.doors.size()) + " doors";
    cv::putText(canvas, title, cv::Point(x, H + 18), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    x += static_cast<int>(title.size()) * 8 + 12;
    for (const auto& [label, count] : labels) {
      std::uint8_t c[3];
      LabelColour(label, c);
      if (x + 120 > W) break;
      cv::rectangle(canvas, cv::Rect(x, H + 8, 14, 14), cv::Scalar(c[2], c[1], c[0]), cv::FILLED);
      cv::putText(canvas, label, cv::Point(x + 18, H + 20), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      x += 24 + static_cast<int>(label.size()) * 8;
    }
  }
  return ImageFromBgr(canvas);
}

}  // namespace semex::io
