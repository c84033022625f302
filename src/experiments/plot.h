#pragma once
/// @file Line figures drawn with PLplot (cairo devices): each figure is written as PNG (PLplot's
/// memcairo pixels, encoded by libpng) and SVG (svgcairo), through a temporary name and a rename,
/// so a figure appears whole or not at all. PLplot keeps global state: call from one thread at a
/// time.
#include <complex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/types.h"

namespace maglev::experiments {

enum class LineStyle { kSolid = 1, kDashed = 3, kDotted = 2, kDashDot = 6 };

struct Series {
  std::string label;
  std::vector<double> x, y;
  int color = 1;  ///< 1 black, 2 blue, 3 red, 4 green, 5 orange, 6 purple, 7 grey, 8 cyan
  LineStyle style = LineStyle::kSolid;
  /// A glyph (UTF-8, e.g. "●", "▲") at every `marker_every`-th point and in the legend; empty:
  /// none. Curves that coincide stay apart by style and glyph.
  std::string marker;
  int marker_every = 1;
  int marker_phase = 0;  ///< the first glyph at marker_every·phase/8 (0–7): curves that coincide
                         ///< show their glyphs side by side
};

/// A curve through (x, y) in `color` and `style`, without glyphs.
inline Series line_series(std::string label, std::vector<double> x, std::vector<double> y,
                          int color, LineStyle style = LineStyle::kSolid) {
  Series s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  s.style = style;
  return s;
}

/// A vector's entries as a series coordinate.
inline std::vector<double> as_series_data(const Vector& v) {
  return {v.data(), v.data() + v.size()};
}

/// The Bode curves of sampled frequency response values (value[k] at omega[k]): 20·log10|G|
/// and the phase in degrees, unwrapped to within 180° of the previous point; both labelled,
/// coloured and styled alike.
std::pair<Series, Series> bode_series(const std::vector<double>& omega,
                                      const std::vector<std::complex<double>>& value,
                                      const std::string& label, int color, LineStyle style);

/// A shaded range of y (e.g. a range the paper gives), over the x range [x_lo, x_hi] (the
/// whole panel when unset); a colour box in the legend.
struct Band {
  double lo = 0, hi = 0;
  std::optional<double> x_lo, x_hi;
  std::string label;
  int color = 7;
};

/// A straight line across the panel at a value of x (vertical) or of y (horizontal), with a
/// short label beside it (e.g. the Nyquist frequency, ratio 1, a saturation limit).
struct Rule {
  double at = 0;
  std::string label;
  int color = 1;
  LineStyle style = LineStyle::kDashed;
};

enum class LegendPlace { kTopLeft, kTopRight, kBottomLeft, kBottomRight, kOutsideRight };

struct Panel {
  std::string title, xlabel, ylabel;
  bool log_x = false, log_y = false;
  std::vector<Series> series;
  std::vector<Band> bands;
  std::vector<Rule> x_rules, y_rules;  ///< y_rules widen the y range to show themselves
  /// The y range (in data units), clipping what lies outside; unset: from the data.
  std::optional<std::pair<double, double>> y_range;
  /// Short lines of text between the title and the axes, left, in red (e.g. points not drawn
  /// and why).
  std::vector<std::string> notes;
  bool legend = true;
  /// Where the legend sits: inside the axes in a corner the data leave free, or outside, right
  /// of the axes (narrowed for it: set on every panel of a figure so that all keep one width).
  LegendPlace legend_place = LegendPlace::kTopLeft;
  /// No axes, no data: only the legend of `series` and `bands`, centred in the panel (a
  /// figure's shared legend in a grid cell of its own, so that it hides nothing).
  bool legend_only = false;
  /// Tick labels at chosen data values (e.g. ω = π/2, π, 2π, 4π) instead of the automatic ones;
  /// empty: automatic. A log axis spanning at most three decades gets 1–2–5 labels by itself.
  std::vector<std::pair<double, std::string>> x_ticks, y_ticks;
};

struct Figure {
  std::string title;  ///< drawn across the top, above the legend band; empty: none
  int rows = 1, cols = 1;
  std::vector<Panel> panels;  ///< row-major, rows·cols
  int width_px = 1400, height_px = 1000;
  /// A legend shared by every panel, in a band across the top of the figure, outside the
  /// axes (entries side by side); empty: none.
  std::vector<Series> legend;
  int legend_columns = 0;  ///< entries per line of the band; 0: all on one line
  int legend_band_px = 60;
};

enum class FigureFormat { kPng, kSvg };

/// Writes `stem`.png or `stem`.svg. Non-positive values on a log axis are left out.
/// InvalidInput when the file cannot be written.
void draw_figure(const Figure& figure, const std::string& stem, FigureFormat format);
/// Writes `stem`.png and `stem`.svg.
void draw_figure(const Figure& figure, const std::string& stem);

/// Every `factor`-th point of a series (factor ≥ 1), so that a long time series stays light.
std::vector<double> decimate(const std::vector<double>& v, std::size_t factor);

}  // namespace maglev::experiments
