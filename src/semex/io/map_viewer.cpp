// The interactive map viewer page (map_viewer.hpp): the run's data as one JSON document, the
// pictures it needs, and the page's script, style and skeleton (viewer/, embedded at build time).
#include "semex/io/map_viewer.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <utility>

#include "semex/base/error.hpp"
#include "semex/io/cv_convert.hpp"
#include "semex/io/image_io.hpp"
#include "semex/io/map_io.hpp"
#include "semex/io/svg_plot.hpp"
#include "semex/io/internal/viewer_assets.hpp"
#include "semex/io/world_draw.hpp"
#include "semex/map/construct_cells.hpp"
#include "semex/world/load.hpp"

namespace semex::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Map coordinates to a tenth of a millimetre, probabilities to 1e-4: the page needs no more,
// and 2,000 nodes stay about a megabyte of JSON. Dividing by the power of ten (rather than
// multiplying by its inverse) gives the double nearest the decimal, which prints short.
double Round(double v, int digits = 4) {
  const double scale = std::pow(10.0, digits);
  return std::isfinite(v) ? std::round(v * scale) / scale : 0.0;
}

json Xy(const Eigen::Vector2d& p) { return json::array({Round(p.x()), Round(p.y())}); }
json Xyt(const Pose2& T) { return json::array({Round(T.x()), Round(T.y()), Round(T.yaw())}); }

template <typename Matrix>
json Flat(const Matrix& m) {
  json out = json::array();
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) out.push_back(Round(m(r, c), 7));
  }
  return out;
}

json Probabilities(const std::vector<double>& p) {
  json out = json::array();
  for (const double v : p) out.push_back(Round(v));
  return out;
}

std::string Hex(const std::array<std::uint8_t, 3>& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

std::array<std::uint8_t, 3> ConstructRgb(const map::Construct& c) {
  std::string label = c.label;
  std::transform(label.begin(), label.end(), label.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  std::array<std::uint8_t, 3> rgb{};
  LabelColour(label, rgb.data());
  return rgb;
}

// The images the page refers to, each once: the classified views of every node, then each
// TR's verification and far-side images.
class ImageTable {
 public:
  int Add(const std::string& path) {
    if (path.empty()) return -1;
    const auto it = index_.find(path);
    if (it != index_.end()) return it->second;
    paths_.push_back(path);
    return index_[path] = static_cast<int>(paths_.size()) - 1;
  }
  const std::vector<std::string>& paths() const { return paths_; }

 private:
  std::vector<std::string> paths_;
  std::map<std::string, int> index_;
};

// The three views the classifier saw (older maps mark none as localization-only).
json Views(const map::ImageNode& n, ImageTable& images) {
  json out = json::array();
  for (const map::NodeView& v : n.views) {
    if (v.localization_only) continue;
    out.push_back({{"img", images.Add(v.image)}, {"label", v.label}, {"yaw", Round(v.yaw_in_robot)}, {"probs", Probabilities(v.probabilities)}});
  }
  return out;
}

json Nodes(const map::HybridMap& m, ImageTable& images) {
  json out = json::array();
  for (const map::ImageNode& n : m.nodes) {
    out.push_back({{"id", n.id},
                   {"c", n.construct},
                   {"p", Xyt(n.T_map_node)},
                   {"o", Xyt(n.T_odom_node)},
                   {"cov", Flat(n.covariance)},
                   {"t", Round(n.stamp_s, 3)},
                   {"probs", Probabilities(n.probabilities)},
                   {"views", Views(n, images)}});
  }
  return out;
}

json Constructs(const map::HybridMap& m) {
  json out = json::array();
  for (const map::Construct& c : m.constructs) {
    out.push_back({{"id", c.id}, {"label", c.label}, {"name", c.name}, {"colour", Hex(ConstructRgb(c))},
                   {"probs", Probabilities(c.probabilities)}, {"nodes", c.nodes}});
  }
  return out;
}

json Edges(const map::HybridMap& m) {
  json out = json::array();
  for (const map::MapEdge& e : m.edges) out.push_back({e.from, e.to, e.kind == map::EdgeKind::kLoop ? 1 : 0});
  return out;
}

json Trs(const map::HybridMap& m, ImageTable& images) {
  json out = json::array();
  for (const map::TransitionRegion& t : m.trs) {
    std::vector<int> from = t.seen_from;
    for (const map::TrObservation& o : t.observations) from.push_back(o.node);
    std::sort(from.begin(), from.end());
    from.erase(std::unique(from.begin(), from.end()), from.end());
    out.push_back({{"id", t.id},
                   {"mid", Xy(t.midpoint)},
                   {"ends", json::array({Xy(t.endpoints.a), Xy(t.endpoints.b)})},
                   {"cov", Flat(t.covariance)},
                   {"width", Round(t.width_m)},
                   {"depth", Round(t.depth_m)},
                   {"constructs", json::array({t.construct_a, t.construct_b})},
                   {"status", map::ToString(t.status)},
                   {"visited", t.visited},
                   {"loop_closed", t.loop_closed},
                   {"loop_similarity", Round(t.loop_similarity)},
                   {"seen_from", from},
                   {"closest", t.closest_node},
                   {"ver_img", images.Add(t.verification_image)},
                   {"ver_probs", Probabilities(t.verification_probabilities)},
                   {"far_img", images.Add(t.far_side_image)}});
  }
  return out;
}

// Poses as [t, x, y, yaw] (to 10 ms, 1 mm, 1 mrad), thinned to one per 20 cm or 0.35 rad of
// motion (and the last): a long run's ground truth at the simulator's rate would otherwise be
// most of the page.
json Trajectory(const std::vector<StampedPose>& poses) {
  json out = json::array();
  const StampedPose* kept = nullptr;
  for (size_t i = 0; i < poses.size(); ++i) {
    const StampedPose& p = poses[i];
    const bool last = i + 1 == poses.size();
    if (kept && !last && (p.second.translation() - kept->second.translation()).norm() < 0.2 &&
        std::abs(std::remainder(p.second.yaw() - kept->second.yaw(), 2 * M_PI)) < 0.35) {
      continue;
    }
    out.push_back({Round(p.first, 2), Round(p.second.x(), 3), Round(p.second.y(), 3), Round(p.second.yaw(), 3)});
    kept = &p;
  }
  return out;
}

// The nodes' poses by stamp: the replay's path when the run folder has no trajectory file.
std::vector<StampedPose> NodeTrajectory(const map::HybridMap& m) {
  std::vector<StampedPose> out;
  for (const map::ImageNode& n : m.nodes) out.emplace_back(n.stamp_s, n.T_map_node);
  std::stable_sort(out.begin(), out.end(), [](const StampedPose& a, const StampedPose& b) { return a.first < b.first; });
  return out;
}

// The cells of `g` that were seen (not unknown), as a cell box [x0, y0, x1, y1) with a margin
// of two cells; the whole grid when none was seen.
std::array<int, 4> SeenBox(const grid::OccupancyGrid& g) {
  int x0 = g.width(), y0 = g.height(), x1 = -1, y1 = -1;
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      if (g.at(ix, iy) == grid::Cell::kUnknown) continue;
      x0 = std::min(x0, ix), y0 = std::min(y0, iy), x1 = std::max(x1, ix), y1 = std::max(y1, iy);
    }
  }
  if (x1 < 0) return {0, 0, g.width(), g.height()};
  return {std::max(0, x0 - 2), std::max(0, y0 - 2), std::min(g.width(), x1 + 3), std::min(g.height(), y1 + 3)};
}

std::string DataUri(const char* mime, const std::vector<std::uint8_t>& bytes) {
  return std::string("data:") + mime + ";base64," + Base64(std::string(bytes.begin(), bytes.end()));
}

// The grid's seen box as two pictures, one pixel per cell, north up: the grid itself (walls
// dark, free light, never seen grey: the metric level) and each construct's free cells in its
// label's colour, elsewhere transparent (the semantic level, laid over it).
json GridPictures(const grid::OccupancyGrid& g, const map::HybridMap& m) {
  const std::array<int, 4> box = SeenBox(g);
  const int w = box[2] - box[0], h = box[3] - box[1];
  const std::vector<int> owner = map::ConstructCells(g, m);
  std::map<int, std::array<std::uint8_t, 3>> tints;
  for (const map::Construct& c : m.constructs) tints[c.id] = ConstructRgb(c);
  cv::Mat cells(h, w, CV_8UC3), tint(h, w, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  for (int v = 0; v < h; ++v) {
    const int iy = box[3] - 1 - v;
    for (int u = 0; u < w; ++u) {
      const int ix = box[0] + u;
      const grid::Cell c = g.at(ix, iy);
      const std::uint8_t grey = c == grid::Cell::kOccupied ? 45 : c == grid::Cell::kFree ? 250 : 205;
      cells.at<cv::Vec3b>(v, u) = cv::Vec3b(grey, grey, grey);
      const auto it = tints.find(owner[g.Index(ix, iy)]);
      if (it != tints.end()) tint.at<cv::Vec4b>(v, u) = cv::Vec4b(it->second[2], it->second[1], it->second[0], 80);
    }
  }
  std::vector<std::uint8_t> cells_png, tint_png;
  cv::imencode(".png", cells, cells_png);
  cv::imencode(".png", tint, tint_png);
  const Eigen::Vector2d lo = g.origin() + g.resolution() * Eigen::Vector2d(box[0], box[1]);
  return {{"x", Round(lo.x())}, {"y", Round(lo.y())}, {"w", Round(w * g.resolution())}, {"h", Round(h * g.resolution())},
          {"resolution", g.resolution()}, {"cells", DataUri("image/png", cells_png)}, {"tint", DataUri("image/png", tint_png)}};
}

// One image as the base64 of a JPEG (the viewer shows photographs; PNG would be 5x larger).
std::string EmbeddedImage(const std::string& map_dir, const std::string& path, int quality) {
  const robot::Image im = ReadImage((fs::path(map_dir) / path).string());
  cv::Mat rgb(im.height, im.width, CV_8UC3, const_cast<std::uint8_t*>(im.rgb.data())), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, std::clamp(quality, 1, 100)});
  return Base64(std::string(jpeg.begin(), jpeg.end()));
}

// The embedded images, one inert <script type="text/plain"> each: the browser parses them as
// text and the page decodes one only when a panel shows it. Empty when kAuto finds they would
// pass the budget (the report says so).
std::string EmbeddedImages(const std::vector<std::string>& paths, const ViewerOptions& o, ViewerReport& r) {
  std::string out;
  for (size_t i = 0; i < paths.size(); ++i) {
    const std::string b64 = EmbeddedImage(o.map_dir, paths[i], o.jpeg_quality);
    r.image_bytes += b64.size();
    if (o.images == ViewerImages::kAuto && r.image_bytes > o.max_embedded_bytes) {
      char note[160];
      std::snprintf(note, sizeof note, "%zu images would take more than %.0f MB embedded: linked instead (relative to the page)",
                    paths.size(), static_cast<double>(o.max_embedded_bytes) / (1 << 20));
      r.note = note;
      r.image_bytes = 0;
      return {};
    }
    out += "<script type=\"text/plain\" id=\"img-" + std::to_string(i) + "\">" + b64 + "</script>\n";
  }
  r.images_embedded = true;
  return out;
}

// Facts of summary.json the page's header shows (the curves and logs stay out).
json SummaryFacts(const std::string& text) {
  if (text.empty()) return json::object();
  const json s = json::parse(text, nullptr, false);
  if (!s.is_object()) return json::object();
  json out = json::object();
  for (const char* key : {"world", "method", "seed", "terminated", "coverage", "path_length_m", "sim_time_s", "nodes", "loops_closed",
                          "false_loops", "trs_found", "trs_true", "ate_before_m", "ate_after_m", "construct_labels_correct",
                          "construct_labels_scored"}) {
    if (s.contains(key) && (s[key].is_primitive())) out[key] = s[key];
  }
  if (s.contains("grid") && s["grid"].is_object() && s["grid"].contains("agreement")) out["grid_agreement"] = s["grid"]["agreement"];
  return out;
}

// JSON inside a <script> element: "</" would end the element early.
std::string ScriptSafe(std::string text) {
  for (size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) text.replace(at, 2, "<\\/");
  return text;
}

// The skeleton with each {{KEY}} replaced; what is put in is not searched again.
std::string Fill(const std::string& skeleton, const std::map<std::string, std::string>& values) {
  std::string out;
  size_t at = 0;
  for (size_t open = skeleton.find("{{"); open != std::string::npos; open = skeleton.find("{{", at)) {
    const size_t close = skeleton.find("}}", open);
    const auto it = close == std::string::npos ? values.end() : values.find(skeleton.substr(open + 2, close - open - 2));
    if (it == values.end()) break;
    out.append(skeleton, at, open - at).append(it->second);
    at = close + 2;
  }
  return out.append(skeleton, at, std::string::npos);
}

std::string ReadText(const fs::path& path, const InputLimits& limits) {
  if (fs::file_size(path) > limits.DocumentBytes()) throw Error(path.string(), "", "larger than limits.max_document_mb");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in && !in.eof()) throw Error(path.string(), "", "cannot be read");
  return s.str();
}

}  // namespace

ViewerData LoadViewerData(const std::string& dir, const InputLimits& limits) {
  const fs::path d(dir);
  const fs::path map_json = d / "map.json";
  if (!fs::is_regular_file(map_json)) throw Error(map_json.string(), "", "no such file (semex view reads a run folder that semex explore wrote)");
  ViewerData data;
  data.title = fs::absolute(d).lexically_normal().filename().string();
  if (data.title.empty()) data.title = fs::absolute(d).lexically_normal().parent_path().filename().string();
  data.map = LoadMap(map_json.string(), limits);
  if (fs::exists(d / "map.yaml")) data.grid = world::LoadRosMapYaml((d / "map.yaml").string(), limits).grid;
  if (fs::exists(d / "trajectory_estimated.tum")) data.trajectory = ReadTum((d / "trajectory_estimated.tum").string());
  if (fs::exists(d / "trajectory_ground_truth.tum")) data.ground_truth = ReadTum((d / "trajectory_ground_truth.tum").string());
  if (fs::exists(d / "summary.json")) {
    data.summary_json = ReadText(d / "summary.json", limits);
    if (!json::accept(data.summary_json)) throw Error((d / "summary.json").string(), "", "not a JSON document");
  }
  return data;
}

std::string RelativeUrl(const std::string& path) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (const char ch : path) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || std::string("/-._~").find(ch) != std::string::npos) {
      out += ch;
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

std::string MapViewerHtml(const ViewerData& data, const ViewerOptions& options, ViewerReport* report) {
  ViewerReport r;
  ImageTable images;
  json page = {{"title", data.title}, {"classes", data.map.classes}};
  page["nodes"] = Nodes(data.map, images);
  page["trs"] = Trs(data.map, images);
  page["constructs"] = Constructs(data.map);
  page["edges"] = Edges(data.map);
  page["trajectory"] = Trajectory(data.trajectory.empty() ? NodeTrajectory(data.map) : data.trajectory);
  page["ground_truth"] = Trajectory(data.ground_truth);
  page["grid"] = data.grid ? GridPictures(*data.grid, data.map) : json(nullptr);
  page["summary"] = SummaryFacts(data.summary_json);
  r.images = images.paths().size();
  const std::string embedded = options.images == ViewerImages::kLink ? std::string() : EmbeddedImages(images.paths(), options, r);
  page["embedded"] = r.images_embedded;
  page["note"] = r.note;
  json links = json::array();
  for (const std::string& p : images.paths()) links.push_back(r.images_embedded ? p : options.link_prefix + RelativeUrl(p));
  page["images"] = links;
  const std::string html = Fill(viewer::kHtml, {{"TITLE", XmlEscape(data.title)},
                                                {"STYLE", viewer::kStyle},
                                                {"DATA", ScriptSafe(page.dump())},
                                                {"IMAGES", embedded},
                                                {"SCRIPT", viewer::kScript}});
  r.page_bytes = html.size();
  if (report) *report = r;
  return html;
}

}  // namespace semex::io
