#include "semex/io/map_viewer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "semex/base/error.hpp"
#include "semex/io/image_io.hpp"

namespace semex::io {
namespace {

namespace fs = std::filesystem;

// A folder with one 8 x 6 picture per name under images/.
class ImageFolder {
 public:
  explicit ImageFolder(const std::string& name) : dir_(fs::temp_directory_path() / ("semex_viewer_" + name)) {
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "images");
  }
  ~ImageFolder() { fs::remove_all(dir_); }
  void Add(const std::string& path) const {
    robot::Image im;
    im.width = 8;
    im.height = 6;
    im.rgb.assign(8 * 6 * 3, 120);
    WritePng((dir_ / path).string(), im);
  }
  std::string path() const { return dir_.string(); }

 private:
  fs::path dir_;
};

// Two constructs, three nodes (each with three classified views and one kept for
// localization), an odometry and a loop edge, a verified TR between the constructs.
ViewerData TwoRooms() {
  ViewerData d;
  d.title = "two <rooms>";
  map::HybridMap& m = d.map;
  m.classes = {"LAB", "CORRIDOR", "TR", "HTC"};
  m.AddConstruct("lab", "Lab-1");
  m.AddConstruct("corridor", "Corridor");
  const int a = m.AddNode(0, Pose2(1.0, 1.0, 0.0), Eigen::Matrix3d::Identity() * 0.01, 0.0);
  const int b = m.AddNode(0, Pose2(2.0, 1.0, 0.5), Eigen::Matrix3d::Identity() * 0.02, 10.0);
  const int c = m.AddNode(1, Pose2(2.0, 3.0, 1.5), Eigen::Matrix3d::Identity() * 0.03, 20.0);
  for (map::ImageNode& n : m.nodes) {
    for (int k = 0; k < 4; ++k) {
      map::NodeView v;
      v.image = "images/node_" + std::to_string(n.id) + "_view_" + std::to_string(k) + ".png";
      v.localization_only = k == 3;
      if (!v.localization_only) v.probabilities = {0.7, 0.1, 0.1, 0.1}, v.label = "LAB";
      n.views.push_back(v);
    }
    n.probabilities = {0.7, 0.1, 0.1, 0.1};
  }
  m.AddEdge(a, b, Pose2(1.0, 0.0, 0.5), Eigen::Matrix3d::Identity(), map::EdgeKind::kOdometry);
  m.AddEdge(a, c, Pose2(1.0, 2.0, 1.5), Eigen::Matrix3d::Identity(), map::EdgeKind::kLoop);
  map::TransitionRegion t;
  t.midpoint = {2.0, 2.0};
  t.endpoints = {{1.5, 2.0}, {2.5, 2.0}};
  t.width_m = 1.0;
  t.construct_a = 0;
  t.construct_b = 1;
  t.seen_from = {b};
  t.closest_node = b;
  t.status = map::TrStatus::kVerified;
  t.visited = true;
  t.verification_image = "images/node_1_view_0.png";
  t.far_side_image = "images/tr_0_far_side.png";
  m.AddTr(t);
  return d;
}

void WriteImages(const ViewerData& d, const ImageFolder& folder) {
  for (const map::ImageNode& n : d.map.nodes) {
    for (const map::NodeView& v : n.views) folder.Add(v.image);
  }
  folder.Add("images/tr_0_far_side.png");
}

// The JSON document the page's script reads.
nlohmann::json PageData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"semex-data\">";
  const size_t from = html.find(open);
  EXPECT_NE(from, std::string::npos);
  const size_t begin = from + open.size();
  return nlohmann::json::parse(html.substr(begin, html.find("</script>", begin) - begin));
}

TEST(MapViewer, ThePageHoldsTheNodesTrsAndEdgesAndRefersToNothingOnANetwork) {
  ViewerOptions o;
  o.images = ViewerImages::kLink;
  const std::string html = MapViewerHtml(TwoRooms(), o);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_NE(html.find("<title>two &lt;rooms&gt; · semex map viewer</title>"), std::string::npos);
  const nlohmann::json j = PageData(html);
  ASSERT_EQ(j["nodes"].size(), 3u);
  EXPECT_EQ(j["nodes"][1]["id"], 1);
  EXPECT_DOUBLE_EQ(j["nodes"][1]["p"][2].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["nodes"][2]["cov"][8].get<double>(), 0.03);
  EXPECT_EQ(j["nodes"][0]["views"].size(), 3u);  // the classified views, not the localization one
  ASSERT_EQ(j["trs"].size(), 1u);
  EXPECT_EQ(j["trs"][0]["status"], "verified");
  EXPECT_EQ(j["trs"][0]["constructs"], nlohmann::json::array({0, 1}));
  ASSERT_EQ(j["edges"].size(), 2u);
  EXPECT_EQ(j["edges"][1], nlohmann::json::array({0, 2, 1}));  // from, to, loop
  EXPECT_EQ(j["constructs"][1]["name"], "Corridor");
  EXPECT_EQ(j["trajectory"].size(), 3u);  // no trajectory file: the nodes by stamp
  EXPECT_TRUE(j["grid"].is_null());
  // 9 node views and the TR's far side (its verification image is node 1's first view).
  EXPECT_EQ(j["images"].size(), 10u);
  EXPECT_FALSE(j["embedded"].get<bool>());
  EXPECT_EQ(j["images"][0], "images/node_0_view_0.png");
}

TEST(MapViewer, EmbeddedImagesAreJpegTextTheScriptDecodesOnlyWhenShown) {
  const ViewerData d = TwoRooms();
  const ImageFolder folder("embed");
  WriteImages(d, folder);
  ViewerOptions o;
  o.images = ViewerImages::kEmbed;
  o.map_dir = folder.path();
  ViewerReport r;
  const std::string html = MapViewerHtml(d, o, &r);
  EXPECT_TRUE(r.images_embedded);
  EXPECT_EQ(r.images, 10u);
  EXPECT_GT(r.image_bytes, 0u);
  EXPECT_EQ(r.page_bytes, html.size());
  EXPECT_TRUE(PageData(html)["embedded"].get<bool>());
  // Inert text, not <img> elements: nothing is decoded at load. JPEG's base64 starts "/9j/".
  EXPECT_NE(html.find("<script type=\"text/plain\" id=\"img-9\">/9j/"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
}

TEST(MapViewer, AutoLinksTheImagesWhenEmbeddingThemWouldPassTheBudget) {
  const ViewerData d = TwoRooms();
  const ImageFolder folder("auto");
  WriteImages(d, folder);
  ViewerOptions o;
  o.map_dir = folder.path();
  o.link_prefix = "../run%20a/";
  o.max_embedded_bytes = 100;
  ViewerReport r;
  const nlohmann::json j = PageData(MapViewerHtml(d, o, &r));
  EXPECT_FALSE(r.images_embedded);
  EXPECT_NE(r.note.find("linked instead"), std::string::npos);
  EXPECT_EQ(j["images"][0], "../run%20a/images/node_0_view_0.png");
}

TEST(MapViewer, TheGridComesAsTwoPicturesPlacedInTheMapFrame) {
  ViewerData d = TwoRooms();
  grid::OccupancyGrid g(100, 100, 0.05, {-1.0, -1.0}, grid::Cell::kUnknown);
  for (int iy = 20; iy < 80; ++iy) {
    for (int ix = 20; ix < 80; ++ix) g.set(ix, iy, ix == 20 ? grid::Cell::kOccupied : grid::Cell::kFree);
  }
  d.grid = g;
  ViewerOptions o;
  o.images = ViewerImages::kLink;
  const nlohmann::json grid = PageData(MapViewerHtml(d, o))["grid"];
  // The seen cells 20..79 with two cells round them: 18..81, from -1 + 18 * 0.05 = -0.1 m.
  EXPECT_NEAR(grid["x"].get<double>(), -0.1, 1e-9);
  EXPECT_NEAR(grid["y"].get<double>(), -0.1, 1e-9);
  EXPECT_NEAR(grid["w"].get<double>(), 64 * 0.05, 1e-9);
  EXPECT_EQ(grid["cells"].get<std::string>().rfind("data:image/png;base64,", 0), 0u);
  EXPECT_EQ(grid["tint"].get<std::string>().rfind("data:image/png;base64,", 0), 0u);
}

TEST(MapViewer, TextFromTheMapCannotEndTheDataScriptEarly) {
  ViewerData d = TwoRooms();
  d.map.constructs[0].name = "</script><script>alert(1)</script>";
  ViewerOptions o;
  o.images = ViewerImages::kLink;
  const std::string html = MapViewerHtml(d, o);
  EXPECT_EQ(PageData(html)["constructs"][0]["name"], "</script><script>alert(1)</script>");
  EXPECT_EQ(html.find("</script><script>alert"), std::string::npos);
}

TEST(MapViewer, AFolderWithoutMapJsonIsRefusedNamingTheFile) {
  const ImageFolder folder("empty");
  try {
    LoadViewerData(folder.path());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((fs::path(folder.path()) / "map.json").string()), std::string::npos) << e.what();
  }
}

TEST(MapViewer, RelativeUrlsEscapeWhatAUrlWouldMisread) {
  EXPECT_EQ(RelativeUrl("images/node_1_view_0.png"), "images/node_1_view_0.png");
  EXPECT_EQ(RelativeUrl("../my run/#1?.png"), "../my%20run/%231%3F.png");
}

}  // namespace
}  // namespace semex::io
