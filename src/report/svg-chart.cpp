#include "think2sing/report/svg-chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace t2s {
namespace {

constexpr const char* kColors[] = {"#3b6ea8", "#d9822b", "#4c9a5f", "#b5485d", "#7e5ca8", "#8c7b3d"};
constexpr int kWidth = 760, kHeight = 360, kLeft = 70, kRight = 20, kTop = 40, kBottom = 90;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string header(const std::string& title) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(kWidth) + "\" height=\"" + std::to_string(kHeight) +
         "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
         "<text x=\"" + std::to_string(kWidth / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">" + xml_escape(title) + "</text>\n";
}

// Axis with 5 ticks from lo to hi.
std::string y_axis(double lo, double hi, const std::string& label) {
  std::string s;
  const int h = kHeight - kTop - kBottom;
  for (int k = 0; k <= 4; ++k) {
    double v = lo + (hi - lo) * k / 4.0;
    int y = kTop + h - static_cast<int>(h * k / 4.0);
    s += "<line x1=\"" + std::to_string(kLeft) + "\" x2=\"" + std::to_string(kWidth - kRight) + "\" y1=\"" + std::to_string(y) +
         "\" y2=\"" + std::to_string(y) + "\" stroke=\"#e4e4e4\"/>\n";
    s += "<text x=\"" + std::to_string(kLeft - 6) + "\" y=\"" + std::to_string(y + 4) + "\" text-anchor=\"end\">" + num(v) + "</text>\n";
  }
  s += "<text transform=\"translate(16," + std::to_string(kTop + h / 2) + ") rotate(-90)\" text-anchor=\"middle\">" + xml_escape(label) + "</text>\n";
  return s;
}

}  // namespace

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string svg_bar_chart(const std::string& title, const std::vector<std::string>& categories, const std::vector<BarSeries>& series,
                          const std::string& y_label) {
  double hi = 0.0;
  for (const auto& s : series)
    for (double v : s.values) hi = std::max(hi, v);
  if (hi <= 0) hi = 1.0;
  hi *= 1.1;
  std::string svg = header(title) + y_axis(0.0, hi, y_label);
  const int w = kWidth - kLeft - kRight, h = kHeight - kTop - kBottom;
  const double group = categories.empty() ? w : static_cast<double>(w) / categories.size();
  const double bar = group * 0.8 / std::max<std::size_t>(1, series.size());
  for (std::size_t c = 0; c < categories.size(); ++c) {
    for (std::size_t s = 0; s < series.size(); ++s) {
      double v = c < series[s].values.size() ? series[s].values[c] : 0.0;
      double bh = h * v / hi;
      double x = kLeft + group * c + group * 0.1 + bar * s;
      svg += "<rect x=\"" + num(x) + "\" y=\"" + num(kTop + h - bh) + "\" width=\"" + num(bar * 0.92) + "\" height=\"" + num(bh) +
             "\" fill=\"" + kColors[s % 6] + "\"><title>" + xml_escape(series[s].name + " " + categories[c] + ": " + num(v)) + "</title></rect>\n";
    }
    double cx = kLeft + group * (c + 0.5);
    svg += "<text transform=\"translate(" + num(cx) + "," + std::to_string(kTop + h + 12) + ") rotate(35)\">" + xml_escape(categories[c]) + "</text>\n";
  }
  for (std::size_t s = 0; s < series.size() && series.size() > 1; ++s) {
    int y = kTop + 12 * static_cast<int>(s);
    svg += "<rect x=\"" + std::to_string(kWidth - 150) + "\" y=\"" + std::to_string(y - 8) + "\" width=\"10\" height=\"10\" fill=\"" + kColors[s % 6] + "\"/>";
    svg += "<text x=\"" + std::to_string(kWidth - 135) + "\" y=\"" + std::to_string(y + 1) + "\">" + xml_escape(series[s].name) + "</text>\n";
  }
  return svg + "</svg>\n";
}

std::string svg_line_chart(const std::string& title, const std::vector<LineSeries>& series, const std::string& x_label,
                           const std::string& y_label, const std::vector<Band>& bands, const std::vector<double>& markers) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series) {
    for (double v : s.x) x0 = std::min(x0, v), x1 = std::max(x1, v);
    for (double v : s.y)
      if (std::isfinite(v)) y0 = std::min(y0, v), y1 = std::max(y1, v);
  }
  if (!(x1 > x0)) x0 = 0, x1 = 1;
  if (!(y1 > y0)) y0 = std::isfinite(y0) ? y0 - 1 : 0, y1 = y0 + 2;
  const double pad = (y1 - y0) * 0.05;
  y0 -= pad, y1 += pad;
  const int w = kWidth - kLeft - kRight, h = kHeight - kTop - kBottom;
  auto px = [&](double x) { return kLeft + w * (x - x0) / (x1 - x0); };
  auto py = [&](double y) { return kTop + h - h * (y - y0) / (y1 - y0); };
  std::string svg = header(title) + y_axis(y0, y1, y_label);
  for (const auto& b : bands) {
    svg += "<rect x=\"" + num(px(b.x0)) + "\" y=\"" + std::to_string(kTop) + "\" width=\"" + num(px(b.x1) - px(b.x0)) + "\" height=\"" +
           std::to_string(h) + "\" fill=\"#f2d59a\" opacity=\"0.45\"><title>" + xml_escape(b.label) + "</title></rect>\n";
  }
  for (double m : markers) {
    svg += "<line x1=\"" + num(px(m)) + "\" x2=\"" + num(px(m)) + "\" y1=\"" + std::to_string(kTop) + "\" y2=\"" + std::to_string(kTop + h) +
           "\" stroke=\"#999\" stroke-dasharray=\"2,3\"/>\n";
  }
  for (std::size_t s = 0; s < series.size(); ++s) {
    std::string pts;
    for (std::size_t i = 0; i < std::min(series[s].x.size(), series[s].y.size()); ++i) {
      if (!std::isfinite(series[s].y[i])) continue;
      pts += num(px(series[s].x[i])) + "," + num(py(series[s].y[i])) + " ";
    }
    svg += "<polyline fill=\"none\" stroke=\"" + std::string(kColors[s % 6]) + "\" stroke-width=\"1.5\" points=\"" + pts + "\"/>\n";
    int y = kTop + 12 * static_cast<int>(s);
    svg += "<rect x=\"" + std::to_string(kWidth - 150) + "\" y=\"" + std::to_string(y - 8) + "\" width=\"10\" height=\"10\" fill=\"" + kColors[s % 6] + "\"/>";
    svg += "<text x=\"" + std::to_string(kWidth - 135) + "\" y=\"" + std::to_string(y + 1) + "\">" + xml_escape(series[s].name) + "</text>\n";
  }
  for (int k = 0; k <= 5; ++k) {
    double v = x0 + (x1 - x0) * k / 5.0;
    svg += "<text x=\"" + num(px(v)) + "\" y=\"" + std::to_string(kTop + h + 16) + "\" text-anchor=\"middle\">" + num(v) + "</text>\n";
  }
  svg += "<text x=\"" + std::to_string(kLeft + w / 2) + "\" y=\"" + std::to_string(kTop + h + 36) + "\" text-anchor=\"middle\">" + xml_escape(x_label) + "</text>\n";
  return svg + "</svg>\n";
}

}  // namespace t2s
