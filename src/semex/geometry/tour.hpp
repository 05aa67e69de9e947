#pragma once
// Short open tours over a few stops (travelling salesman without the return), given their
// pairwise distances: the offline exploration bound's tour over viewpoints, and the order in
// which the explorer crosses the TRs it knows of (docs/exploration.md, step 7).

#include <vector>

namespace semex::geometry {

/// Length of the open tour start -> order[0] -> order[1] -> ..., given the distance matrix
/// `d` (index 0 is the start, i + 1 is stop i).
double TourLength(const std::vector<std::vector<double>>& d, const std::vector<int>& order);
/// An open tour over stops 0..n-1 from the start (index 0 of the symmetric matrix `d`):
/// nearest neighbour, improved by 2-opt and or-opt until neither shortens it. Deterministic:
/// ties go to the lower index.
std::vector<int> ShortTour(const std::vector<std::vector<double>>& d);
/// An open tour over stops 0..n-1 from the start (index 0 of `d`) for a distance matrix that
/// need not be symmetric (d[a][b] is the cost of going from a to b): nearest neighbour, then
/// 2-opt (reversing a run of stops) and or-opt (moving a run of 1 to 3 stops elsewhere), each
/// move judged on the whole tour's length, until neither shortens it. Deterministic: ties go
/// to the lower index. The explorer orders its pending work with it.
std::vector<int> OpenTour(const std::vector<std::vector<double>>& d);

}  // namespace semex::geometry
