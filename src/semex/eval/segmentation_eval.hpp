#pragma once
// Room segmentation scored against a ground-truth segmentation of the same pixels: the
// area-overlap recall and precision of Bormann et al., "Room Segmentation: Survey,
// Implementation, and Analysis" (ICRA 2016), and Matthews correlation coefficients over cells
// ("zone") and over pairs of cells ("pair"). docs/segmentation.md gives the definitions.
//
// Both inputs are label images of equal size (any pixel order, the same for both): 0 = no
// region, any other value names a region. Ground-truth regions are rooms, the other's are
// segments. Every criterion is computed from the contingency table of (room, segment) pixel
// counts in O(pixels + non-empty table entries).

#include <cstdint>
#include <vector>

namespace semex::eval {

struct SegmentationEvalConfig {
  /// Rooms and segments of fewer pixels are ignored (their pixels count as no region), as the
  /// ipa_room_segmentation evaluation drops regions of at most 100 pixels [pixels].
  int min_region_pixels = 101;
};

struct SegmentationScore {
  // Bormann et al. 2016, as ipa_room_segmentation's EvaluationSegmentation computes them.
  double recall = 0;          ///< mean over rooms of (best-overlapping segment's pixels in it) / (room's pixels)
  double precision = 0;       ///< mean over segments of (best-overlapping room's pixels in it) / (segment's pixels); 0 without segments
  double recall_area = 0;     ///< the same overlaps summed over rooms / all room pixels (area-weighted)
  double precision_area = 0;  ///< summed over segments / all segment pixels; 0 without segments
  // Matthews correlation over the cells that are a room or a segment (or both).
  double mcc_zone = 0;        ///< multi-class MCC (Gorodkin 2004): each cell's room against its segment's matched room
  double mcc_zone_rooms = 0;  ///< mean over rooms of the one-vs-rest binary MCC of the same matching
  double mcc_pair = 0;        ///< binary MCC over all pairs of those cells: same room vs same segment
  int rooms = 0;              ///< rooms scored (at least min_region_pixels)
  int segments = 0;           ///< segments scored
  std::int64_t cells = 0;          ///< cells scored: a room's or a segment's
  std::int64_t room_cells = 0;     ///< cells in a room
  std::int64_t segment_cells = 0;  ///< cells in a segment
  std::int64_t room_cells_without_segment = 0;  ///< room cells no segment covers
  std::int64_t segment_cells_outside_rooms = 0; ///< segment cells in no room
};

/// Scores `segmentation` against `ground_truth` (equal sizes; throws std::invalid_argument
/// when they differ or the ground truth has no room of min_region_pixels).
SegmentationScore ScoreSegmentation(const std::vector<int>& segmentation, const std::vector<int>& ground_truth,
                                    const SegmentationEvalConfig& config = {});

/// Matthews correlation coefficient of a binary confusion matrix; when a marginal is empty
/// (the coefficient is 0/0) it is 1 for a perfect prediction (fp = fn = 0), else 0.
double Mcc(double tp, double fp, double fn, double tn);

}  // namespace semex::eval
