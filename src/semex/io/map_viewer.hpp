#pragma once
// The interactive map viewer (`semex view`, docs/viewer.md): one self-contained HTML page
// showing a saved run folder. The explored grid, the semantic graph (constructs, TRs), the
// image nodes with their edges and the metric layer (covariances, trajectories) are drawn as
// inline SVG by an inline script; pan, zoom, layer toggles, a time slider replaying the
// exploration and a side panel with a node's views or a TR's evidence. Nothing is fetched
// from a network: the page's script, style and data are in the file, and the images either
// too (data URIs, decoded only when a panel shows them) or beside it (relative links).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "semex/base/limits.hpp"
#include "semex/grid/occupancy_grid.hpp"
#include "semex/io/trajectory_io.hpp"
#include "semex/map/hybrid_map.hpp"

namespace semex::io {

/// What a run folder holds for the viewer.
struct ViewerData {
  std::string title;                        ///< shown in the page's header (the folder's name)
  map::HybridMap map;
  std::optional<grid::OccupancyGrid> grid;  ///< map.yaml + map.pgm, absent in older runs
  std::vector<StampedPose> trajectory;      ///< trajectory_estimated.tum (empty: the nodes' stamps)
  std::vector<StampedPose> ground_truth;    ///< trajectory_ground_truth.tum, when present
  std::string summary_json;                 ///< summary.json's text, when present
};

enum class ViewerImages {
  kAuto,   ///< embedded unless they would pass `ViewerOptions::max_embedded_bytes`, then linked
  kEmbed,  ///< embedded as data URIs, whatever their size
  kLink,   ///< referenced relative to the page
};

struct ViewerOptions {
  ViewerImages images = ViewerImages::kAuto;
  std::string map_dir;      ///< the folder the map's image paths are relative to (read when embedding)
  std::string link_prefix;  ///< kLink: the map folder as seen from the page ("" beside it, "../run/")
  std::size_t max_embedded_bytes = 20u << 20;  ///< kAuto: images embedded up to this page share [B]
  int jpeg_quality = 85;    ///< embedded images are re-encoded as JPEG at this quality (1..100)
};

/// What the page came to hold.
struct ViewerReport {
  bool images_embedded = false;
  std::size_t images = 0;          ///< distinct images the page refers to
  std::size_t image_bytes = 0;     ///< their share of the page when embedded (base64) [B]
  std::size_t page_bytes = 0;
  std::string note;                ///< why kAuto linked the images, or empty
};

/// Reads what the viewer shows from run folder `dir`: map.json (required), and when present
/// map.yaml (with its image), trajectory_estimated.tum, trajectory_ground_truth.tum and
/// summary.json. Throws semex::Error naming the file that is missing or bad.
ViewerData LoadViewerData(const std::string& dir, const InputLimits& limits = {});

/// The page for `data`. Embedding reads the images from `options.map_dir` (throws
/// semex::Error naming an image that cannot be read).
std::string MapViewerHtml(const ViewerData& data, const ViewerOptions& options, ViewerReport* report = nullptr);

/// A path as a relative URL: each segment percent-encoded where a URL would misread it.
std::string RelativeUrl(const std::string& path);

}  // namespace semex::io
