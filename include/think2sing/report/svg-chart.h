#pragma once
// Small self-contained SVG charts for reports a person opens in a browser (dataset stats,
// training loss, evaluation). No scripts, no external fonts.
#include <string>
#include <vector>

namespace t2s {

struct BarSeries {
  std::string name;
  std::vector<double> values;  // one per category
};

// Grouped vertical bars: categories along x, one bar per series.
std::string svg_bar_chart(const std::string& title, const std::vector<std::string>& categories,
                          const std::vector<BarSeries>& series, const std::string& y_label);

struct LineSeries {
  std::string name;
  std::vector<double> x, y;
};
struct Band {
  double x0, x1;
  std::string label;
};

// Lines over a shared x axis, with optional shaded bands (e.g. subtitles) and vertical markers.
std::string svg_line_chart(const std::string& title, const std::vector<LineSeries>& series, const std::string& x_label,
                           const std::string& y_label, const std::vector<Band>& bands = {},
                           const std::vector<double>& markers = {});

std::string xml_escape(const std::string& s);

}  // namespace t2s
