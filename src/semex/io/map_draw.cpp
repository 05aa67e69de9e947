#include "semex/io/map_draw.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

#include "semex/geometry/gaussian.hpp"
#include "semex/io/cv_convert.hpp"
#include "semex/io/image_io.hpp"
#include "semex/io/svg_plot.hpp"
#include "semex/io/world_draw.hpp"
#include "semex/map/construct_cells.hpp"

namespace semex::io {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

// Map extent and a world -> pixel transform shared by the PNG and SVG drawings.
struct Frame2 {
  Eigen::Vector2d lo, hi;
  double scale;
  int w, h;
  Eigen::Vector2d Px(const Eigen::Vector2d& p) const { return {(p.x() - lo.x()) * scale + 20, (hi.y() - p.y()) * scale + 20}; }
  /// The map point at the centre of pixel (u, v).
  Eigen::Vector2d At(int u, int v) const { return {(u + 0.5 - 20) / scale + lo.x(), hi.y() - (v + 0.5 - 20) / scale}; }
};

struct TrStyle {
  Rgb colour;
  int width;
};
TrStyle StyleOf(const map::TransitionRegion& t) {
  if (t.status == map::TrStatus::kRejected) return {{{160, 160, 160}}, 1};
  if (t.visited) return {{{0, 140, 0}}, 3};
  return {{{230, 120, 0}}, 3};
}

// What each mark means, as drawn (kind, colour, label).
struct LegendItem {
  enum Kind { kNode, kLine, kDashed } kind;
  Rgb colour;
  const char* text;
};
std::vector<LegendItem> Legend() {
  return {{LegendItem::kNode, {{120, 170, 230}}, "image node (colour: its construct's label)"},
          {LegendItem::kLine, {{0, 140, 0}}, "TR crossed or closed as a loop"},
          {LegendItem::kLine, {{230, 120, 0}}, "TR verified, not crossed"},
          {LegendItem::kLine, {{160, 160, 160}}, "gap rejected"},
          {LegendItem::kDashed, {{220, 0, 0}}, "loop closure edge"}};
}

// The legend's box: a line per item, below the map.
constexpr int kLegendLineH = 16;
int LegendHeight() { return kLegendLineH * static_cast<int>(Legend().size()) + 8; }

Frame2 MakeFrame(const map::HybridMap& m, const grid::OccupancyGrid* g, int max_side) {
  Eigen::Vector2d lo(1e18, 1e18), hi(-1e18, -1e18);
  auto grow = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const map::ImageNode& n : m.nodes) grow(n.T_map_node.translation());
  for (const map::TransitionRegion& t : m.trs) {
    grow(t.endpoints.a);
    grow(t.endpoints.b);
  }
  if (g) {  // the cells seen, not the margin the grid grew by
    for (int iy = 0; iy < g->height(); ++iy) {
      for (int ix = 0; ix < g->width(); ++ix) {
        if (g->at(ix, iy) != grid::Cell::kUnknown) grow(g->CellCenter(ix, iy));
      }
    }
  }
  if (lo.x() > hi.x()) lo = hi = Eigen::Vector2d::Zero();
  lo -= Eigen::Vector2d(1, 1);
  hi += Eigen::Vector2d(1, 1);
  const double scale = (max_side - 40) / std::max(hi.x() - lo.x(), hi.y() - lo.y());
  // The legend gets a strip of its own under the map, so that it hides nothing.
  return {lo, hi, scale, std::max(static_cast<int>((hi.x() - lo.x()) * scale) + 40, 310),
          static_cast<int>((hi.y() - lo.y()) * scale) + 40 + LegendHeight() + 4};
}

Eigen::Vector2d NodeCentroid(const map::HybridMap& m, const map::Construct& c) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const int id : c.nodes) sum += m.FindNode(id)->T_map_node.translation();
  return sum / static_cast<double>(c.nodes.size());
}

Rgb ConstructColour(const map::HybridMap& m, int construct) {
  Rgb c{{128, 128, 128}};
  if (const map::Construct* k = m.FindConstruct(construct)) {
    std::string label = k->label;
    std::transform(label.begin(), label.end(), label.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    LabelColour(label, c.data());
  }
  return c;
}

// The grid under the graph, one RGB pixel per picture pixel: walls dark, never seen grey,
// free space light, tinted by the construct it belongs to. White without a grid.
cv::Mat Underlay(const map::HybridMap& m, const grid::OccupancyGrid* g, const Frame2& f) {
  cv::Mat img(f.h, f.w, CV_8UC3, cv::Scalar(255, 255, 255));
  if (!g) return img;
  const std::vector<int> owner = map::ConstructCells(*g, m);
  std::vector<int> ids;
  std::vector<Rgb> tints;
  for (const map::Construct& c : m.constructs) {
    ids.push_back(c.id);
    const Rgb k = ConstructColour(m, c.id);
    // A quarter of the label's colour over near-white: the walls stay the strongest mark.
    tints.push_back({static_cast<std::uint8_t>(0.72 * 250 + 0.28 * k[0]), static_cast<std::uint8_t>(0.72 * 250 + 0.28 * k[1]),
                     static_cast<std::uint8_t>(0.72 * 250 + 0.28 * k[2])});
  }
  for (int v = 0; v < f.h; ++v) {
    auto* row = img.ptr<cv::Vec3b>(v);
    for (int u = 0; u < f.w; ++u) {
      const Eigen::Vector2i c = g->WorldToCell(f.At(u, v));
      Rgb px{{205, 205, 205}};
      if (g->InBounds(c.x(), c.y())) {
        const grid::Cell cell = g->at(c.x(), c.y());
        if (cell == grid::Cell::kOccupied) {
          px = {{45, 45, 45}};
        } else if (cell == grid::Cell::kFree) {
          px = {{250, 250, 250}};
          const int o = owner[g->Index(c.x(), c.y())];
          const auto it = std::find(ids.begin(), ids.end(), o);
          if (it != ids.end()) px = tints[static_cast<size_t>(it - ids.begin())];
        }
      }
      row[u] = cv::Vec3b(px[2], px[1], px[0]);
    }
  }
  return img;
}

cv::Scalar Bgr(const Rgb& c) { return cv::Scalar(c[2], c[1], c[0]); }

}  // namespace

robot::Image DrawMap(const map::HybridMap& m, const grid::OccupancyGrid* grid, int max_side_px) {
  const Frame2 f = MakeFrame(m, grid, max_side_px);
  cv::Mat img = Underlay(m, grid, f);
  auto P = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d q = f.Px(p);
    return cv::Point(static_cast<int>(q.x()), static_cast<int>(q.y()));
  };
  for (const map::MapEdge& e : m.edges) {
    const map::ImageNode* a = m.FindNode(e.from);
    const map::ImageNode* b = m.FindNode(e.to);
    if (!a || !b) continue;
    const bool loop = e.kind == map::EdgeKind::kLoop;
    cv::line(img, P(a->T_map_node.translation()), P(b->T_map_node.translation()), loop ? cv::Scalar(0, 0, 220) : cv::Scalar(90, 90, 90),
             loop ? 2 : 1, cv::LINE_AA);
  }
  for (const map::ImageNode& n : m.nodes) {
    cv::circle(img, P(n.T_map_node.translation()), 5, Bgr(ConstructColour(m, n.construct)), cv::FILLED, cv::LINE_AA);
    cv::circle(img, P(n.T_map_node.translation()), 5, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  }
  for (const map::TransitionRegion& t : m.trs) {
    const TrStyle s = StyleOf(t);
    cv::line(img, P(t.endpoints.a), P(t.endpoints.b), Bgr(s.colour), s.width, cv::LINE_AA);
    const Ellipse2 e = CovarianceEllipse(t.covariance, 3.0);
    cv::ellipse(img, P(t.midpoint), cv::Size(std::max(1, static_cast<int>(e.major * f.scale)), std::max(1, static_cast<int>(e.minor * f.scale))),
                -e.angle * 180.0 / M_PI, 0, 360, Bgr(s.colour), 1, cv::LINE_AA);
    cv::putText(img, "TR" + std::to_string(t.id), P(t.midpoint) + cv::Point(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.4, Bgr(s.colour), 1, cv::LINE_AA);
  }
  for (const map::Construct& c : m.constructs) {
    if (c.nodes.empty()) continue;
    cv::putText(img, c.name + " (" + c.label + ")", P(NodeCentroid(m, c)) + cv::Point(8, 16), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  }
  // The legend, on a white box in the lower-left corner.
  const std::vector<LegendItem> legend = Legend();
  const int line_h = kLegendLineH, box_w = 300, box_h = LegendHeight();
  const cv::Point corner(4, f.h - box_h - 4);
  cv::rectangle(img, cv::Rect(corner.x, corner.y, box_w, box_h), cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, cv::Rect(corner.x, corner.y, box_w, box_h), cv::Scalar(120, 120, 120), 1);
  for (size_t i = 0; i < legend.size(); ++i) {
    const int y = corner.y + 12 + line_h * static_cast<int>(i);
    const LegendItem& it = legend[i];
    if (it.kind == LegendItem::kNode) {
      cv::circle(img, cv::Point(corner.x + 16, y - 4), 5, Bgr(it.colour), cv::FILLED, cv::LINE_AA);
    } else {
      cv::line(img, cv::Point(corner.x + 6, y - 4), cv::Point(corner.x + 26, y - 4), Bgr(it.colour), it.kind == LegendItem::kLine ? 3 : 2, cv::LINE_AA);
    }
    cv::putText(img, it.text, cv::Point(corner.x + 34, y), cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  }
  return ImageFromBgr(img);
}

std::string MapToSvg(const map::HybridMap& m, const grid::OccupancyGrid* grid) {
  const Frame2 f = MakeFrame(m, grid, 1400);
  std::ostringstream os;
  os.precision(6);
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << f.w << "\" height=\"" << f.h << "\" viewBox=\"0 0 " << f.w << " " << f.h
     << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (grid) {
    os << "<image x=\"0\" y=\"0\" width=\"" << f.w << "\" height=\"" << f.h << "\" href=\"data:image/png;base64,"
       << Base64(EncodePng(ImageFromBgr(Underlay(m, grid, f)))) << "\"/>\n";
  }
  auto hex = [](const Rgb& c) {
    char s[16];
    std::snprintf(s, sizeof(s), "#%02x%02x%02x", c[0], c[1], c[2]);
    return std::string(s);
  };
  for (const map::MapEdge& e : m.edges) {
    const map::ImageNode* a = m.FindNode(e.from);
    const map::ImageNode* b = m.FindNode(e.to);
    if (!a || !b) continue;
    const Eigen::Vector2d p = f.Px(a->T_map_node.translation()), q = f.Px(b->T_map_node.translation());
    const bool loop = e.kind == map::EdgeKind::kLoop;
    os << "<line x1=\"" << p.x() << "\" y1=\"" << p.y() << "\" x2=\"" << q.x() << "\" y2=\"" << q.y() << "\" stroke=\""
       << (loop ? "#d00" : "#555") << "\"" << (loop ? " stroke-dasharray=\"6,4\" stroke-width=\"2\"" : "") << "/>\n";
  }
  for (const map::ImageNode& n : m.nodes) {
    const Eigen::Vector2d p = f.Px(n.T_map_node.translation());
    os << "<circle cx=\"" << p.x() << "\" cy=\"" << p.y() << "\" r=\"5\" fill=\"" << hex(ConstructColour(m, n.construct))
       << "\" stroke=\"#333\"><title>node " << n.id << "</title></circle>\n";
  }
  for (const map::TransitionRegion& t : m.trs) {
    const TrStyle s = StyleOf(t);
    const std::string col = hex(s.colour);
    const Eigen::Vector2d a = f.Px(t.endpoints.a), b = f.Px(t.endpoints.b), mid = f.Px(t.midpoint);
    const Ellipse2 e = CovarianceEllipse(t.covariance, 3.0);
    os << "<line x1=\"" << a.x() << "\" y1=\"" << a.y() << "\" x2=\"" << b.x() << "\" y2=\"" << b.y() << "\" stroke=\"" << col
       << "\" stroke-width=\"" << s.width << "\"/>\n";
    os << "<ellipse cx=\"" << mid.x() << "\" cy=\"" << mid.y() << "\" rx=\"" << std::max(0.5, e.major * f.scale) << "\" ry=\""
       << std::max(0.5, e.minor * f.scale) << "\" transform=\"rotate(" << -e.angle * 180.0 / M_PI << " " << mid.x() << " " << mid.y()
       << ")\" fill=\"none\" stroke=\"" << col << "\"/>\n";
    os << "<text x=\"" << mid.x() + 6 << "\" y=\"" << mid.y() - 6 << "\" fill=\"" << col << "\">TR" << t.id << "</text>\n";
  }
  for (const map::Construct& c : m.constructs) {
    if (c.nodes.empty()) continue;
    const Eigen::Vector2d p = f.Px(NodeCentroid(m, c));
    os << "<text x=\"" << p.x() + 8 << "\" y=\"" << p.y() + 16 << "\">" << XmlEscape(c.name) << " (" << XmlEscape(c.label) << ")</text>\n";
  }
  const std::vector<LegendItem> legend = Legend();
  const int line_h = kLegendLineH, box_h = LegendHeight(), y0 = f.h - box_h - 4;
  os << "<g font-size=\"11\"><rect x=\"4\" y=\"" << y0 << "\" width=\"300\" height=\"" << box_h << "\" fill=\"white\" stroke=\"#888\"/>\n";
  for (size_t i = 0; i < legend.size(); ++i) {
    const LegendItem& it = legend[i];
    const int y = y0 + 12 + line_h * static_cast<int>(i);
    if (it.kind == LegendItem::kNode) {
      os << "<circle cx=\"20\" cy=\"" << y - 4 << "\" r=\"5\" fill=\"" << hex(it.colour) << "\"/>";
    } else {
      os << "<line x1=\"10\" y1=\"" << y - 4 << "\" x2=\"30\" y2=\"" << y - 4 << "\" stroke=\"" << hex(it.colour) << "\" stroke-width=\""
         << (it.kind == LegendItem::kLine ? 3 : 2) << "\"" << (it.kind == LegendItem::kDashed ? " stroke-dasharray=\"6,4\"" : "") << "/>";
    }
    os << "<text x=\"38\" y=\"" << y << "\">" << it.text << "</text>\n";
  }
  os << "</g>\n</svg>\n";
  return os.str();
}

}  // namespace semex::io
