#pragma once
// Self-contained SVG plots for the dataset report: histograms, bar charts, scatter plots.
#include <string>
#include <utility>
#include <vector>

namespace binsynth {

// `bins` equal bins over [lo, hi]; values outside are counted in the end bins.
std::string svgHistogram(const std::string& title, const std::string& xLabel, const std::vector<double>& values, double lo, double hi, int bins);
std::string svgBars(const std::string& title, const std::vector<std::pair<std::string, double>>& bars);
std::string svgScatter(const std::string& title, const std::string& xLabel, const std::string& yLabel, const std::vector<std::pair<double, double>>& points,
                       bool equalAxes);

// Escapes &, <, >, " for HTML and SVG text.
std::string escapeXml(const std::string& s);

}  // namespace binsynth
