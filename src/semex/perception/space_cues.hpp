#pragma once
// The laser cues of a construct's explored space (Mozos et al. 2007), measured on the robot's
// own grid by map::MeasureSpace and weighed by the construct label model (construct_label.hpp).

namespace semex::perception {

/// The geometry of a construct's explored free space, measured on the robot's own grid
/// (map::MeasureSpace). All zero (valid = false) while nothing is measured.
struct SpaceCues {
  bool valid = false;
  double area_m2 = 0.0;       ///< free area [m^2]
  double elongation = 1.0;    ///< sqrt of the ratio of the principal second moments of the free cells (>= 1)
  double mean_width_m = 0.0;  ///< free width across the main axis, averaged along it [m]
  double straightness = 0.0;  ///< fraction of the free cells within half the mean width (+ a cell) of the main axis
  int openings = 0;           ///< gap lines (doors, open ends) bordering the space
};

}  // namespace semex::perception
