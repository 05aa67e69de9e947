#include "semex/io/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace semex::io {
namespace {

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

std::string Num(double v) {
  char b[32];
  if (v != 0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-3)) std::snprintf(b, sizeof(b), "%.0e", v);
  else std::snprintf(b, sizeof(b), "%g", v);
  return b;
}

std::string Fixed(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.1f", v);
  return b;
}

}  // namespace

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<double> NiceTicks(double lo, double hi, int count, bool log) {
  std::vector<double> t;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || (log && !(lo > 0))) return {lo};
  if (log) {
    for (double p = std::floor(std::log10(lo)); p <= std::ceil(std::log10(hi)) + 1e-9; p += 1.0) t.push_back(std::pow(10.0, p));
    return t;
  }
  const double raw = (hi - lo) / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
  for (double v = std::floor(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

std::string SvgPlot(const PlotSpec& spec) {
  const int W = spec.width, H = spec.height, left = 64, right = 150, top = 34, bottom = 48;
  const double pw = W - left - right, ph = H - top - bottom;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PlotSeries& s : spec.series) {
    for (const Eigen::Vector2d& p : s.points) {
      if (!p.allFinite() || (spec.log_x && p.x() <= 0) || (spec.log_y && p.y() <= 0)) continue;
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    }
  }
  const bool empty = !(x1 >= x0);
  if (empty) {  // nothing to plot (every run failed or none has finished): an empty frame
    x0 = spec.log_x ? 1 : 0, x1 = spec.log_x ? 10 : 1;
    y0 = spec.log_y ? 1 : 0, y1 = spec.log_y ? 10 : 1;
  }
  if (!spec.log_y && y0 > 0 && y0 < 0.5 * y1) y0 = 0;  // linear value axes start at zero when near it
  if (!spec.log_x && x0 > 0 && x0 < 0.5 * x1) x0 = 0;
  const std::vector<double> xt = NiceTicks(x0, x1 > x0 ? x1 : x0 + 1, 6, spec.log_x);
  const std::vector<double> yt = NiceTicks(y0, y1 > y0 ? y1 : y0 + 1, 5, spec.log_y);
  x0 = std::min(x0, xt.front()), x1 = std::max(x1, xt.back()), y0 = std::min(y0, yt.front()), y1 = std::max(y1, yt.back());
  auto tx = [&](double v) { return spec.log_x ? std::log10(v) : v; };
  auto ty = [&](double v) { return spec.log_y ? std::log10(v) : v; };
  auto X = [&](double v) { return left + pw * (tx(v) - tx(x0)) / std::max(1e-12, tx(x1) - tx(x0)); };
  auto Y = [&](double v) { return top + ph * (1.0 - (ty(v) - ty(y0)) / std::max(1e-12, ty(y1) - ty(y0))); };
  std::string o = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(W) + "\" height=\"" + std::to_string(H) +
                  "\" viewBox=\"0 0 " + std::to_string(W) + " " + std::to_string(H) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o += "<text x=\"" + std::to_string(W / 2) + "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" + XmlEscape(spec.title) + "</text>\n";
  for (const double v : xt) {
    o += "<line x1=\"" + Fixed(X(v)) + "\" y1=\"" + Fixed(top) + "\" x2=\"" + Fixed(X(v)) + "\" y2=\"" + Fixed(top + ph) + "\" stroke=\"#eee\"/>\n";
    o += "<text x=\"" + Fixed(X(v)) + "\" y=\"" + Fixed(top + ph + 16) + "\" text-anchor=\"middle\">" + Num(v) + "</text>\n";
  }
  for (const double v : yt) {
    o += "<line x1=\"" + Fixed(left) + "\" y1=\"" + Fixed(Y(v)) + "\" x2=\"" + Fixed(left + pw) + "\" y2=\"" + Fixed(Y(v)) + "\" stroke=\"#eee\"/>\n";
    o += "<text x=\"" + Fixed(left - 6) + "\" y=\"" + Fixed(Y(v) + 4) + "\" text-anchor=\"end\">" + Num(v) + "</text>\n";
  }
  o += "<rect x=\"" + Fixed(left) + "\" y=\"" + Fixed(top) + "\" width=\"" + Fixed(pw) + "\" height=\"" + Fixed(ph) + "\" fill=\"none\" stroke=\"#333\"/>\n";
  o += "<text x=\"" + Fixed(left + pw / 2) + "\" y=\"" + std::to_string(H - 10) + "\" text-anchor=\"middle\">" + XmlEscape(spec.x_label) + "</text>\n";
  o += "<text transform=\"translate(16," + Fixed(top + ph / 2) + ") rotate(-90)\" text-anchor=\"middle\">" + XmlEscape(spec.y_label) + "</text>\n";
  if (empty) o += "<text x=\"" + Fixed(left + pw / 2) + "\" y=\"" + Fixed(top + ph / 2) + "\" text-anchor=\"middle\" fill=\"#999\">no data</text>\n";
  int legend = 0;
  for (size_t k = 0; k < spec.series.size(); ++k) {
    const PlotSeries& s = spec.series[k];
    if (s.points.empty()) continue;
    const std::string colour = s.colour.empty() ? kPalette[k % 8] : s.colour;
    std::string pts;
    for (const Eigen::Vector2d& p : s.points) {
      if (!p.allFinite() || (spec.log_x && p.x() <= 0) || (spec.log_y && p.y() <= 0)) continue;
      if (s.line) {
        pts += Fixed(X(p.x())) + "," + Fixed(Y(p.y())) + " ";
      } else {
        o += "<circle cx=\"" + Fixed(X(p.x())) + "\" cy=\"" + Fixed(Y(p.y())) + "\" r=\"3\" fill=\"" + colour + "\" fill-opacity=\"0.7\"/>\n";
      }
    }
    if (s.line && !pts.empty()) o += "<polyline points=\"" + pts + "\" fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.5\"/>\n";
    const double ly = top + 10 + 18 * legend++;
    o += "<rect x=\"" + Fixed(left + pw + 10) + "\" y=\"" + Fixed(ly - 8) + "\" width=\"12\" height=\"10\" fill=\"" + colour + "\"/>\n";
    o += "<text x=\"" + Fixed(left + pw + 28) + "\" y=\"" + Fixed(ly + 1) + "\">" + XmlEscape(s.name) + "</text>\n";
  }
  o += "</svg>\n";
  return o;
}

}  // namespace semex::io
