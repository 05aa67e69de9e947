// Room segmentation against ground truth: recall / precision (Bormann et al. 2016) and MCC.

#include "semex/eval/segmentation_eval.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>

namespace semex::eval {
namespace {

// One non-empty entry of the contingency table: `n` cells of room `room` (0 = none) and
// segment `segment` (0 = none).
struct Entry {
  int room = 0;
  int segment = 0;
  std::int64_t n = 0;
};

struct Table {
  std::vector<std::int64_t> room_size;     ///< index 1..rooms; [0] unused
  std::vector<std::int64_t> segment_size;  ///< index 1..segments; [0] unused
  std::vector<Entry> entries;              ///< cells of a room or a segment only
  std::int64_t cells = 0;
};

// Labels renumbered 1..K in ascending order of the label value (0 = none), regions of fewer
// than `min_pixels` pixels made none. `count` receives K.
std::vector<int> DenseIds(const std::vector<int>& labels, int min_pixels, int* count) {
  std::map<int, std::int64_t> size;
  for (const int l : labels) {
    if (l != 0) ++size[l];
  }
  std::unordered_map<int, int> id;
  int k = 0;
  for (const auto& [label, n] : size) {
    if (n >= min_pixels) id[label] = ++k;
  }
  *count = k;
  std::vector<int> out(labels.size(), 0);
  int last_label = 0, last_id = 0;  // labels come in runs along image rows
  for (size_t p = 0; p < labels.size(); ++p) {
    if (labels[p] == 0) continue;
    if (labels[p] != last_label) {
      const auto it = id.find(labels[p]);
      last_label = labels[p];
      last_id = it == id.end() ? 0 : it->second;
    }
    out[p] = last_id;
  }
  return out;
}

Table BuildTable(const std::vector<int>& rooms, int room_count, const std::vector<int>& segments, int segment_count) {
  Table t;
  t.room_size.assign(static_cast<size_t>(room_count) + 1, 0);
  t.segment_size.assign(static_cast<size_t>(segment_count) + 1, 0);
  const auto stride = static_cast<std::uint64_t>(segment_count) + 1;
  std::unordered_map<std::uint64_t, std::int64_t> counts;
  for (size_t p = 0; p < rooms.size(); ++p) {
    const int r = rooms[p], s = segments[p];
    if (r == 0 && s == 0) continue;
    ++t.cells;
    ++t.room_size[static_cast<size_t>(r)];
    ++t.segment_size[static_cast<size_t>(s)];
    ++counts[static_cast<std::uint64_t>(r) * stride + static_cast<std::uint64_t>(s)];
  }
  t.room_size[0] = t.segment_size[0] = 0;
  for (const auto& [key, n] : counts) {
    t.entries.push_back({static_cast<int>(key / stride), static_cast<int>(key % stride), n});
  }
  // A fixed order makes the sums (and ties in the matching) independent of hashing.
  std::sort(t.entries.begin(), t.entries.end(), [](const Entry& a, const Entry& b) {
    return a.room != b.room ? a.room < b.room : a.segment < b.segment;
  });
  return t;
}

double Choose2(std::int64_t n) { return 0.5 * static_cast<double>(n) * static_cast<double>(n - 1); }

// Recall and precision: each room's best-overlapping segment and each segment's
// best-overlapping room (Bormann et al. 2016, Sec. IV-A), averaged per region and by area.
void ScoreOverlaps(const Table& t, SegmentationScore* s) {
  std::vector<std::int64_t> best_of_room(t.room_size.size(), 0), best_of_segment(t.segment_size.size(), 0);
  for (const Entry& e : t.entries) {
    if (e.room == 0 || e.segment == 0) continue;
    best_of_room[static_cast<size_t>(e.room)] = std::max(best_of_room[static_cast<size_t>(e.room)], e.n);
    best_of_segment[static_cast<size_t>(e.segment)] = std::max(best_of_segment[static_cast<size_t>(e.segment)], e.n);
  }
  double sum = 0, overlap = 0, area = 0;
  for (size_t i = 1; i < t.room_size.size(); ++i) {
    sum += static_cast<double>(best_of_room[i]) / static_cast<double>(t.room_size[i]);
    overlap += static_cast<double>(best_of_room[i]);
    area += static_cast<double>(t.room_size[i]);
  }
  s->recall = sum / s->rooms;
  s->recall_area = overlap / area;
  if (s->segments == 0) return;  // nothing found: precision stays 0
  sum = overlap = area = 0;
  for (size_t j = 1; j < t.segment_size.size(); ++j) {
    sum += static_cast<double>(best_of_segment[j]) / static_cast<double>(t.segment_size[j]);
    overlap += static_cast<double>(best_of_segment[j]);
    area += static_cast<double>(t.segment_size[j]);
  }
  s->precision = sum / s->segments;
  s->precision_area = overlap / area;
}

// Each segment matched to the room it overlaps most (ties: the lower room), 0 when it
// overlaps none; a cell's predicted room is its segment's match (0 without a segment).
std::vector<int> MatchSegments(const Table& t) {
  std::vector<int> match(t.segment_size.size(), 0);
  std::vector<std::int64_t> best(t.segment_size.size(), 0);
  for (const Entry& e : t.entries) {  // rooms ascending: a tie keeps the lower room
    if (e.room == 0 || e.segment == 0 || e.n <= best[static_cast<size_t>(e.segment)]) continue;
    best[static_cast<size_t>(e.segment)] = e.n;
    match[static_cast<size_t>(e.segment)] = e.room;
  }
  return match;
}

// Zone MCC: every scored cell classified by its segment's matched room, against its room,
// with "no room" as a class of its own. Multi-class (Gorodkin's R_K) and per room.
void ScoreZones(const Table& t, SegmentationScore* s) {
  const std::vector<int> match = MatchSegments(t);
  const size_t classes = t.room_size.size();  // 0 = no room, 1..rooms
  std::vector<double> truth(classes, 0), predicted(classes, 0), correct(classes, 0);
  for (const Entry& e : t.entries) {
    const int pred = match[static_cast<size_t>(e.segment)];
    truth[static_cast<size_t>(e.room)] += static_cast<double>(e.n);
    predicted[static_cast<size_t>(pred)] += static_cast<double>(e.n);
    if (pred == e.room) correct[static_cast<size_t>(pred)] += static_cast<double>(e.n);
  }
  const long double n = static_cast<long double>(t.cells);
  long double c = 0, pt = 0, pp = 0, tt = 0;
  for (size_t k = 0; k < classes; ++k) {
    c += correct[k];
    pt += static_cast<long double>(predicted[k]) * truth[k];
    pp += static_cast<long double>(predicted[k]) * predicted[k];
    tt += static_cast<long double>(truth[k]) * truth[k];
  }
  const long double den = std::sqrt((n * n - pp) * (n * n - tt));
  s->mcc_zone = den > 0 ? static_cast<double>((c * n - pt) / den) : (c == n ? 1.0 : 0.0);
  double sum = 0;
  for (size_t k = 1; k < classes; ++k) {
    const double tp = correct[k], fp = predicted[k] - tp, fn = truth[k] - tp;
    sum += Mcc(tp, fp, fn, static_cast<double>(t.cells) - tp - fp - fn);
  }
  s->mcc_zone_rooms = sum / s->rooms;
}

// Pair MCC: over all unordered pairs of scored cells, "same room" against "same segment",
// counted from the table: pairs inside one entry are the pairs in the same room and segment.
void ScorePairs(const Table& t, SegmentationScore* s) {
  double tp = 0, same_room = 0, same_segment = 0;
  for (const Entry& e : t.entries) {
    if (e.room != 0 && e.segment != 0) tp += Choose2(e.n);
  }
  for (size_t i = 1; i < t.room_size.size(); ++i) same_room += Choose2(t.room_size[i]);
  for (size_t j = 1; j < t.segment_size.size(); ++j) same_segment += Choose2(t.segment_size[j]);
  const double fp = same_segment - tp, fn = same_room - tp;
  s->mcc_pair = Mcc(tp, fp, fn, Choose2(t.cells) - tp - fp - fn);
}

}  // namespace

double Mcc(double tp, double fp, double fn, double tn) {
  const long double den = std::sqrt(static_cast<long double>(tp + fp) * (tp + fn) * (tn + fp) * (tn + fn));
  if (!(den > 0)) return fp == 0 && fn == 0 ? 1.0 : 0.0;
  return static_cast<double>((static_cast<long double>(tp) * tn - static_cast<long double>(fp) * fn) / den);
}

SegmentationScore ScoreSegmentation(const std::vector<int>& segmentation, const std::vector<int>& ground_truth,
                                    const SegmentationEvalConfig& config) {
  if (segmentation.size() != ground_truth.size()) {
    throw std::invalid_argument("ScoreSegmentation: the segmentation has " + std::to_string(segmentation.size()) +
                                " cells, the ground truth " + std::to_string(ground_truth.size()));
  }
  SegmentationScore s;
  const std::vector<int> rooms = DenseIds(ground_truth, config.min_region_pixels, &s.rooms);
  if (s.rooms == 0) {
    throw std::invalid_argument("ScoreSegmentation: the ground truth has no room of " + std::to_string(config.min_region_pixels) +
                                " cells or more");
  }
  const std::vector<int> segments = DenseIds(segmentation, config.min_region_pixels, &s.segments);
  const Table t = BuildTable(rooms, s.rooms, segments, s.segments);
  s.cells = t.cells;
  for (const Entry& e : t.entries) {
    if (e.room != 0) s.room_cells += e.n;
    if (e.segment != 0) s.segment_cells += e.n;
    if (e.segment == 0) s.room_cells_without_segment += e.n;
    if (e.room == 0) s.segment_cells_outside_rooms += e.n;
  }
  ScoreOverlaps(t, &s);
  ScoreZones(t, &s);
  ScorePairs(t, &s);
  return s;
}

}  // namespace semex::eval
