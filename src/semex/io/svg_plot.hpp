#pragma once
// Small, dependency-free SVG charts for the benchmark report: lines or points per series,
// linear or log axes with round-number ticks, a legend. Self-contained (no scripts, no fonts
// fetched), so the report page works offline.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace semex::io {

struct PlotSeries {
  std::string name;
  std::vector<Eigen::Vector2d> points;
  bool line = true;        ///< joined in order; false: markers only
  std::string colour;      ///< CSS colour; empty: from the palette by index
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  bool log_x = false, log_y = false;  ///< log axes ignore values <= 0
  int width = 640, height = 400;
};

/// The chart as an <svg> element (UTF-8 text, no XML prolog). Empty series are skipped; with
/// no data the axes are drawn with a "no data" note.
std::string SvgPlot(const PlotSpec& spec);

/// Round tick values covering [lo, hi] (about `count` of them; powers of ten when `log`).
std::vector<double> NiceTicks(double lo, double hi, int count, bool log);

/// Escapes &, <, >, " for XML text and attributes.
std::string XmlEscape(const std::string& s);

}  // namespace semex::io
