#pragma once
// Segmentations as images (docs/formats.md, "Segmentation images"). Written: a 16-bit grey
// PNG whose pixel value is the segment's label (0 = no segment), and a colour picture (one
// colour per segment over the map in grey). Read: either of those, or an ipa
// room-segmentation ground truth (`*_gt_segmentation.png`: the map with black lines at room
// boundaries; the 8-connected components of its pixels above 250 are the rooms).

#include <string>
#include <vector>

#include "semex/base/limits.hpp"
#include "semex/grid/occupancy_grid.hpp"

namespace semex::io {

/// How a label image's pixels were read.
enum class LabelConvention {
  kLabels16,        ///< 16-bit grey: the value is the label
  kColours,         ///< 8-bit colour with some non-grey pixel: each non-grey colour is a segment, grey is none
  kIpaGroundTruth,  ///< 8-bit grey: the 8-connected components of the pixels above 250
};
const char* LabelConventionName(LabelConvention c);

/// Labels in image order: row 0 is the top of the picture (the largest y of a map).
struct LabelImage {
  int width = 0;
  int height = 0;
  std::vector<int> labels;  ///< width × height, row-major; 0 = no segment
  LabelConvention convention = LabelConvention::kLabels16;
};

/// Reads a label image in any of the conventions above; throws semex::Error naming the file
/// when it is missing, not an image, above limits.max_image_pixels or 16-bit with colour.
LabelImage ReadLabelImage(const std::string& path, const InputLimits& limits = {});

/// Writes `image` as a 16-bit grey PNG, atomically. Throws std::invalid_argument for a label
/// outside 0..65535 or a size that does not match, semex::Error naming the file when writing fails.
void WriteLabelImage(const std::string& path, const LabelImage& image);

/// Writes a colour picture of `image` (PNG, atomically): segments in saturated colours (two
/// labels share one only beyond a few hundred), other pixels grey from `background` (same
/// size, its row 0 at the top: occupied black, free white, unknown grey) or black without one.
/// It reads back as kColours.
void WriteLabelColourImage(const std::string& path, const LabelImage& image, const grid::OccupancyGrid* background = nullptr);

/// A grid's per-cell labels (grid.Index order, row 0 at the bottom) in image order.
LabelImage LabelImageFromGrid(const std::vector<int>& cell_labels, int width, int height);

}  // namespace semex::io
