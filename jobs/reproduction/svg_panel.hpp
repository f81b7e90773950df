// Plot panels drawn as inline SVG, for self-contained HTML reports (the reproduction
// report, reproduction_report.cpp): line plots with markers, error bars, reference bands and
// lines, categorical x axes and a legend, two panels per row.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace porodem::svg {

// A marker without an error bar.
inline constexpr double kNoBar = std::numeric_limits<double>::quiet_NaN();

struct Line {
  std::string label, colour;
  std::vector<double> x, y;
  bool dashed = false;
  double width = 1.6;
};
struct Marker {
  double x, y, lo = kNoBar, hi = kNoBar;  // lo, hi: an error bar
  std::string colour, title;
  bool hollow = false;
  double r = 3.5;
};
struct Legend {
  std::string label, colour;
  bool dashed = false, band = false, dot = false;
};
struct Band {
  bool vertical;  // an x range (true) or a y range
  double a, b;
  std::string colour;
};
struct HLine {
  double y;
  std::string colour;
  bool dashed = true;
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Line> lines;
  std::vector<Marker> markers;
  std::vector<Band> bands;
  std::vector<HLine> hlines;
  std::vector<Legend> legend;
  std::vector<std::string> categories;  // x tick labels at 0, 1, ... (categorical x)
  std::optional<double> x_min, x_max, y_min, y_max;
};

// One <svg> holding the panels side by side (two per row), labelled for screen readers.
std::string svg_of(const std::vector<Panel>& panels, const std::string& label);

// A number with `significant` digits ("-" when not finite), as panels label their ticks.
std::string num(double v, int significant = 4);
// An SVG coordinate with at most two decimals.
std::string px(double v);
// The i-th colour of the palette, and the colour of the paper's reference marks.
std::string colour(std::size_t i);
extern const char* const kPaper;

}  // namespace porodem::svg
