#include "jobs/reproduction/svg_panel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "jobs/text_utilities.hpp"

namespace porodem::svg {
namespace {

std::vector<double> ticks(double lo, double hi, int target = 5) {
  std::vector<double> out;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * mag) {
      step = m * mag;
      break;
    }
  for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step)
    out.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return out;
}

constexpr double kPanelW = 440, kPlotH = 250, kLeft = 62, kRight = 14, kTop = 28, kBottom = 46,
                 kLegendRow = 16;

double panel_height(const Panel& p, std::size_t extra_rows = 0) {
  return kTop + kPlotH + kBottom + (!p.categories.empty() ? 50 : 0) +
         kLegendRow * static_cast<double>(p.legend.size() + extra_rows) + 6;
}

std::string render_panel(const Panel& p, double ox, double oy) {
  // Ranges: every drawn value, then the panel's own bounds.
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  auto see_x = [&](double v) { if (std::isfinite(v)) { x0 = std::min(x0, v); x1 = std::max(x1, v); } };
  auto see_y = [&](double v) { if (std::isfinite(v)) { y0 = std::min(y0, v); y1 = std::max(y1, v); } };
  for (const auto& l : p.lines) {
    for (double v : l.x) see_x(v);
    for (double v : l.y) see_y(v);
  }
  for (const auto& m : p.markers) {
    see_x(m.x);
    see_y(m.y);
    see_y(m.lo);
    see_y(m.hi);
  }
  for (const auto& b : p.bands) {
    if (b.vertical) see_x(b.a), see_x(b.b);
    else see_y(b.a), see_y(b.b);
  }
  for (const auto& h : p.hlines) see_y(h.y);
  if (p.x_min) x0 = *p.x_min;
  if (p.x_max) x1 = *p.x_max;
  if (p.y_min) y0 = *p.y_min;
  if (p.y_max) y1 = *p.y_max;
  if (!std::isfinite(x0)) x0 = 0, x1 = 1;
  if (!std::isfinite(y0)) y0 = 0, y1 = 1;
  if (x1 <= x0) x1 = x0 + (x0 == 0 ? 1 : std::abs(x0) * 0.1);
  if (y1 <= y0) y1 = y0 + (y0 == 0 ? 1 : std::abs(y0) * 0.1);
  if (!p.y_max) y1 += (y1 - y0) * 0.06;
  if (!p.y_min && y0 != 0) y0 -= (y1 - y0) * 0.06;
  const double w = kPanelW - kLeft - kRight, h = kPlotH;
  const double ax = ox + kLeft, ay = oy + kTop;
  auto X = [&](double v) { return ax + (v - x0) / (x1 - x0) * w; };
  auto Y = [&](double v) { return ay + h - (v - y0) / (y1 - y0) * h; };
  auto clamp_y = [&](double v) { return std::clamp(v, y0, y1); };

  std::string s;
  s += "<text class=\"ptitle\" x=\"" + px(ax) + "\" y=\"" + px(oy + 16) + "\">" + markup_escape(p.title) + "</text>";
  s += "<rect class=\"frame\" x=\"" + px(ax) + "\" y=\"" + px(ay) + "\" width=\"" + px(w) + "\" height=\"" + px(h) + "\"/>";
  for (const auto& b : p.bands) {
    if (b.vertical)
      s += "<rect x=\"" + px(X(std::max(b.a, x0))) + "\" y=\"" + px(ay) + "\" width=\"" +
           px(std::max(0.0, X(std::min(b.b, x1)) - X(std::max(b.a, x0)))) + "\" height=\"" + px(h) +
           "\" fill=\"" + b.colour + "\" fill-opacity=\"0.13\"/>";
    else
      s += "<rect x=\"" + px(ax) + "\" y=\"" + px(Y(clamp_y(b.b))) + "\" width=\"" + px(w) + "\" height=\"" +
           px(std::max(0.0, Y(clamp_y(b.a)) - Y(clamp_y(b.b)))) + "\" fill=\"" + b.colour + "\" fill-opacity=\"0.13\"/>";
  }
  // Grid and ticks.
  if (p.categories.empty()) {
    for (double t : ticks(x0, x1)) {
      s += "<line class=\"grid\" x1=\"" + px(X(t)) + "\" x2=\"" + px(X(t)) + "\" y1=\"" + px(ay) + "\" y2=\"" + px(ay + h) + "\"/>";
      s += "<text class=\"tick\" text-anchor=\"middle\" x=\"" + px(X(t)) + "\" y=\"" + px(ay + h + 14) + "\">" + num(t, 3) + "</text>";
    }
  } else {
    for (std::size_t i = 0; i < p.categories.size(); ++i) {
      const double x = X(static_cast<double>(i));
      s += "<text class=\"tick\" text-anchor=\"end\" transform=\"translate(" + px(x + 3) + "," + px(ay + h + 10) +
           ") rotate(-35)\">" + markup_escape(p.categories[i]) + "</text>";
    }
  }
  for (double t : ticks(y0, y1)) {
    s += "<line class=\"grid\" x1=\"" + px(ax) + "\" x2=\"" + px(ax + w) + "\" y1=\"" + px(Y(t)) + "\" y2=\"" + px(Y(t)) + "\"/>";
    s += "<text class=\"tick\" text-anchor=\"end\" x=\"" + px(ax - 5) + "\" y=\"" + px(Y(t) + 4) + "\">" + num(t, 4) + "</text>";
  }
  const double below = ay + h + (p.categories.empty() ? 34 : 84);
  s += "<text class=\"alabel\" text-anchor=\"middle\" x=\"" + px(ax + w / 2) + "\" y=\"" + px(below) + "\">" + markup_escape(p.x_label) + "</text>";
  s += "<text class=\"alabel\" text-anchor=\"middle\" transform=\"translate(" + px(ox + 14) + "," + px(ay + h / 2) +
       ") rotate(-90)\">" + markup_escape(p.y_label) + "</text>";
  s += "<clipPath id=\"clip" + px(ox) + "_" + px(oy) + "\"><rect x=\"" + px(ax) + "\" y=\"" + px(ay) + "\" width=\"" + px(w) +
       "\" height=\"" + px(h) + "\"/></clipPath><g clip-path=\"url(#clip" + px(ox) + "_" + px(oy) + ")\">";
  for (const auto& hl : p.hlines)
    s += "<line x1=\"" + px(ax) + "\" x2=\"" + px(ax + w) + "\" y1=\"" + px(Y(hl.y)) + "\" y2=\"" + px(Y(hl.y)) +
         "\" stroke=\"" + hl.colour + "\" stroke-width=\"1.3\"" + (hl.dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>";
  for (const auto& l : p.lines) {
    std::string pts;
    for (std::size_t i = 0; i < std::min(l.x.size(), l.y.size()); ++i) {
      if (!std::isfinite(l.x[i]) || !std::isfinite(l.y[i])) continue;
      pts += px(X(l.x[i])) + "," + px(Y(l.y[i])) + " ";
    }
    if (!pts.empty()) pts.pop_back();
    s += "<polyline fill=\"none\" stroke=\"" + l.colour + "\" stroke-width=\"" + px(l.width) + "\"" +
         (l.dashed ? " stroke-dasharray=\"6 4\"" : "") + " points=\"" + pts + "\"><title>" + markup_escape(l.label) +
         "</title></polyline>";
  }
  s += "</g>";
  for (const auto& m : p.markers) {
    if (!std::isfinite(m.x) || !std::isfinite(m.y)) continue;
    if (std::isfinite(m.lo) && std::isfinite(m.hi))
      s += "<line x1=\"" + px(X(m.x)) + "\" x2=\"" + px(X(m.x)) + "\" y1=\"" + px(Y(m.lo)) + "\" y2=\"" + px(Y(m.hi)) +
           "\" stroke=\"" + m.colour + "\" stroke-width=\"1.4\"/>";
    s += "<circle cx=\"" + px(X(m.x)) + "\" cy=\"" + px(Y(m.y)) + "\" r=\"" + px(m.r) + "\" fill=\"" +
         (m.hollow ? std::string("#fff") : m.colour) + "\" stroke=\"" + m.colour + "\" stroke-width=\"1.4\"><title>" +
         markup_escape(m.title) + "</title></circle>";
  }
  // Legend under the axes.
  double ly = below + 14;
  for (const auto& l : p.legend) {
    const double lx = ox + kLeft;
    if (l.band)
      s += "<rect x=\"" + px(lx) + "\" y=\"" + px(ly - 9) + "\" width=\"22\" height=\"10\" fill=\"" + l.colour +
           "\" fill-opacity=\"0.25\"/>";
    else if (l.dot)
      s += "<circle cx=\"" + px(lx + 11) + "\" cy=\"" + px(ly - 4) + "\" r=\"3.5\" fill=\"" + l.colour + "\"/>";
    else
      s += "<line x1=\"" + px(lx) + "\" x2=\"" + px(lx + 22) + "\" y1=\"" + px(ly - 4) + "\" y2=\"" + px(ly - 4) +
           "\" stroke=\"" + l.colour + "\" stroke-width=\"2\"" + (l.dashed ? " stroke-dasharray=\"5 3\"" : "") + "/>";
    s += "<text class=\"legend\" x=\"" + px(lx + 28) + "\" y=\"" + px(ly) + "\">" + markup_escape(l.label) + "</text>";
    ly += kLegendRow;
  }
  return s;
}

}  // namespace

std::string num(double v, int significant) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

// Coordinates in the SVG: two decimals are plenty.
std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

static const char* kPalette[] = {"#1f4e9c", "#c8501e", "#2a8a3e", "#8a2a8a", "#b08800", "#4a4a4a", "#1a8a8a"};
std::string colour(std::size_t i) { return kPalette[i % (sizeof kPalette / sizeof kPalette[0])]; }
const char* const kPaper = "#7a1f1f";

// One <svg> holding the panels side by side (two per row).
std::string svg_of(const std::vector<Panel>& panels, const std::string& label) {
  const std::size_t per_row = std::min<std::size_t>(2, std::max<std::size_t>(1, panels.size()));
  std::vector<double> row_h;
  for (std::size_t i = 0; i < panels.size(); i += per_row) {
    double hmax = 0;
    for (std::size_t k = i; k < std::min(panels.size(), i + per_row); ++k) hmax = std::max(hmax, panel_height(panels[k]));
    row_h.push_back(hmax);
  }
  double total_h = 0;
  for (double v : row_h) total_h += v;
  if (panels.empty()) total_h = 40;
  const double total_w = kPanelW * static_cast<double>(per_row);
  std::string s = "<svg role=\"img\" aria-label=\"" + markup_escape(label) + "\" viewBox=\"0 0 " + px(total_w) + " " +
                  px(total_h) + "\" width=\"" + px(total_w) + "\" height=\"" + px(total_h) + "\">";
  if (panels.empty())
    s += "<text class=\"legend\" x=\"10\" y=\"24\">no result to draw yet</text>";
  double oy = 0;
  for (std::size_t i = 0, row = 0; i < panels.size(); i += per_row, ++row) {
    for (std::size_t k = i; k < std::min(panels.size(), i + per_row); ++k)
      s += render_panel(panels[k], kPanelW * static_cast<double>(k - i), oy);
    oy += row_h[row];
  }
  return s + "</svg>";
}

}  // namespace porodem::svg
