// semex view: the interactive map viewer of a run folder, one self-contained HTML file
// (io/map_viewer, docs/viewer.md).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "semex/io/files.hpp"
#include "semex/io/map_viewer.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;

io::ViewerImages ParseImages(const std::string& name) {
  if (name == "embed") return io::ViewerImages::kEmbed;
  if (name == "link") return io::ViewerImages::kLink;
  return io::ViewerImages::kAuto;
}

// The map folder as seen from the page's folder, as a URL prefix ("" when the page is in it).
std::string LinkPrefix(const std::string& dir, const std::string& out) {
  const fs::path from = fs::weakly_canonical(fs::absolute(out)).parent_path();
  const fs::path rel = fs::weakly_canonical(fs::absolute(dir)).lexically_relative(from);
  if (rel.empty() || rel == ".") return "";
  return io::RelativeUrl(rel.generic_string()) + "/";
}

}  // namespace

void AddViewCommand(CLI::App& app) {
  struct Args {
    std::string dir, out, images = "auto";
    double max_embed_mb = 20.0;
    int quality = 85;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("view", "Write an interactive viewer of a run folder: one self-contained HTML file (docs/viewer.md)");
  cmd->add_option("dir", a->dir, "run folder written by semex explore (map.json, map.yaml, trajectories, images/)")->required();
  cmd->add_option("--out", a->out, "page to write (default: DIR/viewer.html)");
  cmd->add_option("--images", a->images, "auto (embedded unless past --max-embed-mb, then linked), embed, or link (relative to the page)")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "embed", "link"}));
  cmd->add_option("--max-embed-mb", a->max_embed_mb, "auto: embedded images up to this size [MB]")->capture_default_str()->check(InRange(Positive()));
  cmd->add_option("--jpeg-quality", a->quality, "embedded images are re-encoded as JPEG at this quality")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->callback([a]() {
    const io::ViewerData data = io::LoadViewerData(a->dir);
    const std::string out = a->out.empty() ? (fs::path(a->dir) / "viewer.html").string() : a->out;
    CheckWritableFile(out, "--out");
    io::ViewerOptions options;
    options.images = ParseImages(a->images);
    options.map_dir = a->dir;
    options.link_prefix = LinkPrefix(a->dir, out);
    options.max_embedded_bytes = static_cast<std::size_t>(a->max_embed_mb * (1 << 20));
    options.jpeg_quality = a->quality;
    io::ViewerReport report;
    io::WriteFileAtomic(out, io::MapViewerHtml(data, options, &report));
    std::printf("wrote %s: %zu nodes, %zu TRs, %zu images %s, %.1f MB\n", out.c_str(), data.map.nodes.size(), data.map.trs.size(),
                report.images, report.images_embedded ? "embedded" : "linked", static_cast<double>(report.page_bytes) / (1 << 20));
    if (!report.note.empty()) std::printf("note: %s\n", report.note.c_str());
  });
}

}  // namespace semex::app
