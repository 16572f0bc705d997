#include "jobs/report_plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace binsynth {

std::string escapeXml(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

namespace {

constexpr double kW = 380, kH = 240, kL = 62, kR = 12, kT = 28, kB = 40;  // size and margins

std::string frame(const std::string& title, const std::string& body) {
  return fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" font-family=\"sans-serif\" font-size=\"11\">"
                     "<rect width=\"100%\" height=\"100%\" fill=\"white\"/><text x=\"{}\" y=\"16\" font-size=\"13\" font-weight=\"bold\">{}</text>{}</svg>\n",
                     kW, kH, kW, kH, kL, escapeXml(title), body);
}

// A tick label: whole numbers where the axis spans 10 or more, else two decimals.
std::string tick(double v, double span) {
  if (v != 0 && (std::abs(v) >= 1e6 || std::abs(v) < 1e-2)) return fmt::format("{:.1e}", v);
  return span >= 10 || std::abs(v - std::round(v)) < 1e-9 ? fmt::format("{:.0f}", v) : fmt::format("{:.2f}", v);
}

// Axes with 5 ticks on each (values lo..hi mapped to the plot area).
std::string axes(double x0, double x1, double y0, double y1, const std::string& xLabel, const std::string& yLabel) {
  std::string s = fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"black\"/><line x1=\"{0}\" y1=\"{3}\" x2=\"{0}\" y2=\"{1}\" stroke=\"black\"/>",
                              kL, kH - kB, kW - kR, kT);
  for (int i = 0; i <= 4; ++i) {
    const double fx = kL + i * (kW - kL - kR) / 4, fy = kH - kB - i * (kH - kT - kB) / 4;
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", fx, kH - kB + 14, tick(x0 + i * (x1 - x0) / 4, x1 - x0));
    s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>", kL - 4, fy + 4, tick(y0 + i * (y1 - y0) / 4, y1 - y0));
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", (kL + kW - kR) / 2, kH - 6, escapeXml(xLabel));
  if (!yLabel.empty()) s += fmt::format("<text x=\"12\" y=\"{}\" transform=\"rotate(-90 12 {})\" text-anchor=\"middle\">{}</text>", kH / 2, kH / 2, escapeXml(yLabel));
  return s;
}

}  // namespace

std::string svgHistogram(const std::string& title, const std::string& xLabel, const std::vector<double>& values, double lo, double hi, int bins) {
  if (!(hi > lo)) hi = lo + 1;
  std::vector<double> count(bins, 0);
  for (double v : values) count[std::clamp(static_cast<int>(std::floor((v - lo) / (hi - lo) * bins)), 0, bins - 1)] += 1;
  const double top = std::max(1.0, *std::max_element(count.begin(), count.end()));
  std::string body = axes(lo, hi, 0, top, xLabel, "count");
  const double bw = (kW - kL - kR) / bins;
  for (int b = 0; b < bins; ++b) {
    const double h = count[b] / top * (kH - kT - kB);
    body += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#4878d0\"><title>{}</title></rect>", kL + b * bw + 0.5,
                        kH - kB - h, std::max(0.5, bw - 1), h, count[b]);
  }
  return frame(title + fmt::format(" (n = {})", values.size()), body);
}

std::string svgBars(const std::string& title, const std::vector<std::pair<std::string, double>>& bars) {
  double top = 1;
  for (const auto& b : bars) top = std::max(top, b.second);
  std::string body = axes(0, 0, 0, top, "", "count");
  const double bw = (kW - kL - kR) / std::max<size_t>(1, bars.size());
  for (size_t i = 0; i < bars.size(); ++i) {
    const double h = bars[i].second / top * (kH - kT - kB), x = kL + i * bw;
    body += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#ee854a\"><title>{}</title></rect>", x + 2, kH - kB - h,
                        std::max(1.0, bw - 4), h, bars[i].second);
    body += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\" font-size=\"10\">{}</text>", x + bw / 2, kH - kB + 26, escapeXml(bars[i].first));
  }
  // The x-axis ticks of axes() are meaningless for bars: cover them.
  body += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"16\" fill=\"white\" opacity=\"1\"/>", kL - 20, kH - kB + 2, kW - kL + 20);
  for (size_t i = 0; i < bars.size(); ++i)
    body += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\" font-size=\"10\">{}</text>", kL + i * bw + bw / 2, kH - kB + 14, tick(bars[i].second, 10));
  return frame(title, body);
}

std::string svgScatter(const std::string& title, const std::string& xLabel, const std::string& yLabel, const std::vector<std::pair<double, double>>& pts,
                       bool equalAxes) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& [x, y] : pts) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  if (pts.empty()) x0 = y0 = 0, x1 = y1 = 1;
  const double pad = 0.05 * std::max({x1 - x0, y1 - y0, 1.0});
  x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
  if (equalAxes) {  // one unit is as long on both axes
    const double sx = (x1 - x0) / (kW - kL - kR), sy = (y1 - y0) / (kH - kT - kB), s = std::max(sx, sy);
    const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    x0 = cx - s * (kW - kL - kR) / 2, x1 = cx + s * (kW - kL - kR) / 2, y0 = cy - s * (kH - kT - kB) / 2, y1 = cy + s * (kH - kT - kB) / 2;
  }
  std::string body = axes(x0, x1, y0, y1, xLabel, yLabel);
  for (const auto& [x, y] : pts)
    body += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2.5\" fill=\"#6acc64\" stroke=\"#2a7a2a\" stroke-width=\"0.5\"/>",
                        kL + (x - x0) / (x1 - x0) * (kW - kL - kR), kH - kB - (y - y0) / (y1 - y0) * (kH - kT - kB));
  return frame(title, body);
}

}  // namespace binsynth
