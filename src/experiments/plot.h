#pragma once
/// @file Line figures drawn with PLplot (cairo devices): each figure is written as PNG
/// (pngcairo) and SVG (svgcairo), through a temporary name and a rename, so a figure appears
/// whole or not at all. PLplot keeps global state: call from one thread at a time.
#include <string>
#include <utility>
#include <vector>

namespace maglev::experiments {

enum class LineStyle { kSolid = 1, kDashed = 3, kDotted = 2 };

struct Series {
  std::string label;
  std::vector<double> x, y;
  int color = 1;  ///< 1 black, 2 blue, 3 red, 4 green, 5 orange, 6 purple, 7 grey, 8 cyan
  LineStyle style = LineStyle::kSolid;
  bool markers = false;  ///< a symbol at every point (for short series, e.g. RMS against ω)
};

struct Panel {
  std::string title, xlabel, ylabel;
  bool log_x = false, log_y = false;
  std::vector<Series> series;
  bool legend = true;
  /// Axes narrowed to leave room right of them for the legend (set on every panel of a figure
  /// so that all keep one width); otherwise the legend sits inside, top left.
  bool legend_outside = false;
  /// No axes, no data: only the legend of `series`, centred in the panel (a figure's shared
  /// legend in a grid cell of its own, so that it hides nothing).
  bool legend_only = false;
  /// Tick labels at chosen data values (e.g. ω = π/2, π, 2π, 4π) instead of the automatic ones;
  /// empty: automatic. A log axis spanning at most three decades gets 1–2–5 labels by itself.
  std::vector<std::pair<double, std::string>> x_ticks, y_ticks;
};

struct Figure {
  std::string title;
  int rows = 1, cols = 1;
  std::vector<Panel> panels;  ///< row-major, rows·cols
  int width_px = 1400, height_px = 1000;
};

/// Writes `stem`.png and `stem`.svg. Non-positive values on a log axis are left out.
/// InvalidInput when a file cannot be written.
void draw_figure(const Figure& figure, const std::string& stem);

/// Every `factor`-th point of a series (factor ≥ 1), so that a long time series stays light.
std::vector<double> decimate(const std::vector<double>& v, std::size_t factor);

}  // namespace maglev::experiments
