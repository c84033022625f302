#include "experiments/plot.h"

#include <plplot/plstream.h>
#include <png.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>

#include "core/errors.h"
#include "core/number_text.h"

namespace maglev::experiments {

std::pair<Series, Series> bode_series(const std::vector<double>& omega,
                                      const std::vector<std::complex<double>>& value,
                                      const std::string& label, int color, LineStyle style) {
  Series mag = line_series(label, {}, {}, color, style), ph = mag;
  double prev = 0.0;
  for (std::size_t k = 0; k < omega.size(); ++k) {
    double phase = std::arg(value[k]) * 180.0 / std::numbers::pi;
    if (k > 0) {  // unwrapped: within 180° of the previous point
      while (phase - prev > 180.0) phase -= 360.0;
      while (phase - prev < -180.0) phase += 360.0;
    }
    prev = phase;
    mag.x.push_back(omega[k]);
    mag.y.push_back(20.0 * std::log10(std::abs(value[k])));
    ph.x.push_back(omega[k]);
    ph.y.push_back(phase);
  }
  return {std::move(mag), std::move(ph)};
}

std::vector<double> decimate(const std::vector<double>& v, std::size_t factor) {
  if (factor <= 1) return v;
  std::vector<double> out;
  out.reserve(v.size() / factor + 1);
  for (std::size_t i = 0; i < v.size(); i += factor) out.push_back(v[i]);
  return out;
}

namespace {

/// The colour map 0 of every figure: index → RGB (0 the background, 9 the grid).
constexpr int kPalette[10][3] = {{255, 255, 255}, {0, 0, 0},      {31, 119, 180},  {214, 39, 40},
                                 {44, 160, 44},   {255, 127, 14}, {148, 103, 189}, {127, 127, 127},
                                 {23, 190, 207},  {200, 200, 200}};
/// Bands use these indices: a translucent copy of a palette colour each.
constexpr int kFirstBandColor = 10;
constexpr double kBandAlpha = 0.18;

void set_palette(plstream& p) {
  p.scmap0n(16);
  for (int i = 0; i < 10; ++i) p.scol0(i, kPalette[i][0], kPalette[i][1], kPalette[i][2]);
}

/// The translucent colour index of `band`-th band drawn in `color` (set here, used at once).
int band_color(plstream& p, int band, int color) {
  const int index = kFirstBandColor + band % 6;
  const auto& c = kPalette[std::clamp(color, 0, 9)];
  p.scol0a(index, c[0], c[1], c[2], kBandAlpha);
  return index;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

double tx(double v, bool log) { return log ? std::log10(v) : v; }

/// The points of a polyline that a viewport `columns` pixels wide over [x0, x1] can show: each
/// run of consecutive points in one pixel column becomes its lowest and its highest point, in
/// the order they come (the vertical stroke the run fills at that width); runs of one or two
/// points stay whole. The line then fills the same pixels, with fewer segments to render.
void keep_column_envelope(std::vector<PLFLT>& x, std::vector<PLFLT>& y, double x0, double x1,
                          double columns) {
  if (!(x1 > x0) || !(columns >= 1) || x.size() <= 2 * static_cast<std::size_t>(columns)) return;
  const double per_unit = columns / (x1 - x0);
  auto column = [&](double v) { return static_cast<long>(std::floor((v - x0) * per_unit)); };
  std::size_t out = 0;
  for (std::size_t i = 0; i < x.size();) {
    const long c = column(x[i]);
    std::size_t end = i + 1;
    while (end < x.size() && column(x[end]) == c) ++end;
    if (end - i <= 2) {
      for (; i < end; ++i, ++out) {
        x[out] = x[i];
        y[out] = y[i];
      }
      continue;
    }
    std::size_t lo = i, hi = i;
    for (std::size_t k = i + 1; k < end; ++k) {
      if (y[k] < y[lo]) lo = k;
      if (y[k] > y[hi]) hi = k;
    }
    for (std::size_t k : {std::min(lo, hi), std::max(lo, hi)}) {
      x[out] = x[k];
      y[out] = y[k];
      ++out;
    }
    i = end;
  }
  x.resize(out);
  y.resize(out);
}

/// 1–2–5 labels on a log axis (range in log10) of at most three decades; none (PLplot's own
/// decade labels) for a wider one.
std::vector<std::pair<double, std::string>> log_ticks(const Range& r) {
  std::vector<std::pair<double, std::string>> t;
  if (r.hi - r.lo > 3.0) return t;
  for (int e = static_cast<int>(std::floor(r.lo)); e <= static_cast<int>(std::ceil(r.hi)); ++e)
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, e);
      if (std::log10(v) < r.lo || std::log10(v) > r.hi) continue;
      t.emplace_back(v, significant_text(v, 6));  // printf's %g
    }
  return t;
}
bool usable(double v, bool log) { return std::isfinite(v) && (!log || v > 0); }

/// A panel's place on the page, in normalised page coordinates.
struct Cell {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  /// The viewport at the fractions (a, b) of the width and (c, d) of the height.
  void viewport(plstream& p, double a, double b, double c, double d) const {
    p.vpor(x0 + a * (x1 - x0), x0 + b * (x1 - x0), y0 + c * (y1 - y0), y0 + d * (y1 - y0));
  }
};

/// The text sizes of a figure: PLplot's defaults scaled as its subpages would scale them
/// (1/√rows), times the figure's own factor.
struct TextSize {
  double scale = 1;  ///< of symbols and ticks
  double chr = 1;    ///< of characters
};

/// A panel's legend (one column, pllegend) at `position`, its text `size` times the panels'.
void draw_legend(plstream& p, const std::vector<Series>& series, const std::vector<Band>& bands,
                 const TextSize& text, PLINT position, double size);

/// `page_px`: the page's width in pixels (the panel's line is thinned to what its width shows).
void draw_panel(plstream& p, const Panel& panel, const TextSize& text, const Cell& cell,
                int page_px) {
  if (panel.legend_only) {
    cell.viewport(p, 0.05, 0.95, 0.05, 0.95);
    p.wind(0, 1, 0, 1);
    draw_legend(p, panel.series, panel.bands, text, PL_POSITION_TOP | PL_POSITION_INSIDE, 1.3);
    return;
  }
  Range xr, yr;
  for (const auto& s : panel.series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (usable(s.x[i], panel.log_x) && usable(s.y[i], panel.log_y)) {
        xr.add(tx(s.x[i], panel.log_x));
        yr.add(tx(s.y[i], panel.log_y));
      }
  for (const auto& b : panel.bands)
    for (double v : {b.lo, b.hi})
      if (usable(v, panel.log_y)) yr.add(tx(v, panel.log_y));
  for (const auto& r : panel.y_rules)
    if (usable(r.at, panel.log_y)) yr.add(tx(r.at, panel.log_y));
  if (!xr.valid()) xr = {0, 1};
  if (!yr.valid()) yr = {0, 1};
  if (xr.hi - xr.lo < 1e-12) xr = {xr.lo - 0.5, xr.hi + 0.5};
  if (yr.hi - yr.lo < 1e-300 || (yr.hi - yr.lo) < 1e-9 * std::abs(yr.hi)) {
    const double d = std::max(std::abs(yr.hi) * 0.1, 1e-12);
    yr = {yr.lo - d, yr.hi + d};
  }
  const double pad = 0.05 * (yr.hi - yr.lo);
  yr.lo -= pad;
  yr.hi += pad;
  if (panel.y_range)
    yr = {tx(panel.y_range->first, panel.log_y), tx(panel.y_range->second, panel.log_y)};
  bool markers = false;
  for (const auto& s : panel.series) markers = markers || !s.marker.empty();
  if (markers) {  // a symbol on the frame would be cut in half
    const double xpad = 0.04 * (xr.hi - xr.lo);
    xr.lo -= xpad;
    xr.hi += xpad;
  }
  const auto x_ticks = panel.x_ticks.empty() && panel.log_x ? log_ticks(xr) : panel.x_ticks;
  const auto y_ticks = panel.y_ticks.empty() && panel.log_y ? log_ticks(yr) : panel.y_ticks;
  const bool own_x = !x_ticks.empty(), own_y = !y_ticks.empty();
  // A legend goes outside, right of the axes, so that it never hides data; the left margin
  // leaves room for the y label in narrow multi-panel figures.
  const double axes_right = panel.legend_place == LegendPlace::kOutsideRight ? 0.56 : 0.95;
  cell.viewport(p, 0.20, axes_right, 0.15, 0.88);
  const double axes_px = (axes_right - 0.20) * (cell.x1 - cell.x0) * page_px;
  p.wind(xr.lo, xr.hi, yr.lo, yr.hi);
  // Bands under everything else.
  for (std::size_t k = 0; k < panel.bands.size(); ++k) {
    const Band& b = panel.bands[k];
    if (!usable(b.lo, panel.log_y) || !usable(b.hi, panel.log_y)) continue;
    const double x0 = b.x_lo ? tx(*b.x_lo, panel.log_x) : xr.lo;
    const double x1 = b.x_hi ? tx(*b.x_hi, panel.log_x) : xr.hi;
    const double y0 = std::clamp(tx(b.lo, panel.log_y), yr.lo, yr.hi);
    const double y1 = std::clamp(tx(b.hi, panel.log_y), yr.lo, yr.hi);
    PLFLT bx[4] = {std::max(x0, xr.lo), std::min(x1, xr.hi), std::min(x1, xr.hi),
                   std::max(x0, xr.lo)};
    PLFLT by[4] = {y0, y0, y1, y1};
    p.col0(band_color(p, static_cast<int>(k), b.color));
    p.fill(4, bx, by);
  }
  p.col0(9);
  p.width(0.5);
  p.box(own_x         ? ""
        : panel.log_x ? "ghlf"
                      : "g",
        0, 0,
        own_y         ? ""
        : panel.log_y ? "ghlf"
                      : "g",
        0, 0);
  // Own ticks: a grid line and a label at each chosen value.
  for (const auto& [v, label] : x_ticks) {
    const double x = tx(v, panel.log_x);
    if (!(x >= xr.lo && x <= xr.hi)) continue;
    p.col0(9);
    p.join(x, yr.lo, x, yr.hi);
    p.col0(1);
    p.mtex("b", 1.6, (x - xr.lo) / (xr.hi - xr.lo), 0.5, label.c_str());
  }
  for (const auto& [v, label] : y_ticks) {
    const double y = tx(v, panel.log_y);
    if (!(y >= yr.lo && y <= yr.hi)) continue;
    p.col0(9);
    p.join(xr.lo, y, xr.hi, y);
    p.col0(1);
    p.mtex("lv", 0.6, (y - yr.lo) / (yr.hi - yr.lo), 1.0, label.c_str());
  }
  p.col0(1);
  p.width(1.0);
  p.box(own_x         ? "bcst"
        : panel.log_x ? "bcnstl"
                      : "bcnst",
        0, 0,
        own_y         ? "bcstv"
        : panel.log_y ? "bcnstvl"
                      : "bcnstv",
        0, 0);
  p.lab(panel.xlabel.c_str(), panel.ylabel.c_str(), panel.title.c_str());
  // Rules: a line across the axes and its label beside it, in the rule's colour.
  p.schr(0, 0.8 * text.chr);
  for (const auto& r : panel.x_rules) {
    const double x = tx(r.at, panel.log_x);
    if (!usable(r.at, panel.log_x) || x < xr.lo || x > xr.hi) continue;
    p.col0(r.color);
    p.lsty(static_cast<PLINT>(r.style));
    p.width(1.2);
    p.join(x, yr.lo, x, yr.hi);
    p.ptex(x - 0.008 * (xr.hi - xr.lo), yr.hi - 0.03 * (yr.hi - yr.lo), 0, 1, 1.0,
           r.label.c_str());  // up the line
  }
  for (const auto& r : panel.y_rules) {
    const double y = tx(r.at, panel.log_y);
    if (!usable(r.at, panel.log_y) || y < yr.lo || y > yr.hi) continue;
    p.col0(r.color);
    p.lsty(static_cast<PLINT>(r.style));
    p.width(1.2);
    p.join(xr.lo, y, xr.hi, y);
    p.ptex(xr.hi - 0.01 * (xr.hi - xr.lo), y + 0.035 * (yr.hi - yr.lo), 1, 0, 1.0, r.label.c_str());
  }
  p.lsty(1);
  for (std::size_t k = 0; k < panel.notes.size(); ++k) {
    p.col0(3);
    p.mtex("t", 0.5 + 1.2 * static_cast<double>(k), 0.0, 0.0, panel.notes[k].c_str());
  }
  p.schr(0, text.chr);
  for (const auto& s : panel.series) {
    std::vector<PLFLT> x, y;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (usable(s.x[i], panel.log_x) && usable(s.y[i], panel.log_y)) {
        x.push_back(tx(s.x[i], panel.log_x));
        y.push_back(tx(s.y[i], panel.log_y));
      }
    if (x.empty()) continue;
    p.col0(s.color);
    p.lsty(static_cast<PLINT>(s.style));
    p.width(1.6);
    std::vector<PLFLT> lx = x, ly = y;  // the glyphs below sit on the series' own points
    keep_column_envelope(lx, ly, xr.lo, xr.hi, std::ceil(axes_px));
    p.line(static_cast<PLINT>(lx.size()), lx.data(), ly.data());
    if (!s.marker.empty()) {
      std::vector<PLFLT> mx, my;
      const auto every = static_cast<std::size_t>(std::max(1, s.marker_every));
      // Series k's glyphs start k/(k+1) of a step later, so that coinciding curves show both.
      for (std::size_t i = std::min(x.size() - 1, every * s.marker_phase / 8); i < x.size();
           i += every)
        if (y[i] >= yr.lo && y[i] <= yr.hi) {
          mx.push_back(x[i]);
          my.push_back(y[i]);
        }
      if (!mx.empty())
        p.string(static_cast<PLINT>(mx.size()), mx.data(), my.data(), s.marker.c_str());
    }
  }
  p.lsty(1);
  p.width(1.0);
  if (panel.legend && (!panel.series.empty() || !panel.bands.empty())) {
    PLINT place = PL_POSITION_INSIDE;
    switch (panel.legend_place) {
      case LegendPlace::kTopLeft:
        place |= PL_POSITION_TOP | PL_POSITION_LEFT;
        break;
      case LegendPlace::kTopRight:
        place |= PL_POSITION_TOP | PL_POSITION_RIGHT;
        break;
      case LegendPlace::kBottomLeft:
        place |= PL_POSITION_BOTTOM | PL_POSITION_LEFT;
        break;
      case LegendPlace::kBottomRight:
        place |= PL_POSITION_BOTTOM | PL_POSITION_RIGHT;
        break;
      case LegendPlace::kOutsideRight:
        place = PL_POSITION_RIGHT | PL_POSITION_OUTSIDE;
        break;
    }
    draw_legend(p, panel.series, panel.bands, text, place, 0.55);
  }
}

void draw_legend(plstream& p, const std::vector<Series>& series, const std::vector<Band>& bands,
                 const TextSize& text, PLINT position, double size) {
  const std::size_t n = series.size() + bands.size();
  if (n == 0) return;
  std::vector<PLINT> opt(n), colors(n), styles(n), sym_colors(n), sym_numbers(n, 1), box_colors(n),
      box_patterns(n, 0);
  std::vector<PLFLT> widths(n, 1.6), sym_scales(n, 0.7), box_scales(n, 0.8), box_widths(n, 1.0);
  std::vector<const char*> labels(n), symbols(n, "");
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    opt[k] = PL_LEGEND_LINE | (s.marker.empty() ? 0 : PL_LEGEND_SYMBOL);
    colors[k] = s.color;
    styles[k] = static_cast<PLINT>(s.style);
    sym_colors[k] = s.color;
    labels[k] = s.label.c_str();
    symbols[k] = s.marker.c_str();
  }
  for (std::size_t j = 0; j < bands.size(); ++j) {
    const std::size_t k = series.size() + j;
    opt[k] = PL_LEGEND_COLOR_BOX;
    colors[k] = bands[j].color;
    box_colors[k] = band_color(p, static_cast<int>(j), bands[j].color);
    labels[k] = bands[j].label.c_str();
  }
  const auto count = static_cast<PLINT>(n);
  PLFLT w = 0, h = 0;
  p.schr(0, size * text.chr);
  p.legend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, 0.02, 0.02, 0.05, 0, 1,
           1, count, 1, count, opt.data(), 0.6, 0.5, 1.5, 0.0, colors.data(), labels.data(),
           box_colors.data(), box_patterns.data(), box_scales.data(), box_widths.data(),
           colors.data(), styles.data(), widths.data(), sym_colors.data(), sym_scales.data(),
           sym_numbers.data(), symbols.data());
  p.schr(0, text.chr);
}

/// The legend band's labels: kBandLabelSize times the panels' character height, at most.
constexpr double kBandLabelSize = 1.15;
/// A label's width in character heights per character: DejaVu Sans (cairo's sans face) averages
/// about 0.55 of the height on the figures' labels; with a margin.
constexpr double kCharacterWidth = 0.62;

/// Characters of a UTF-8 string (its lead bytes).
std::size_t characters(const std::string& text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

/// The factor (at most 1) on the current character height so that a line of `longest`
/// characters fits `width` (a fraction of the current viewport's width) and `rows` lines fit its
/// height.
double text_fit(plstream& p, std::size_t longest, double width, int rows) {
  PLFLT x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  p.gvpd(x0, x1, y0, y1);  // the viewport, as fractions of the subpage
  PLFLT sx0 = 0, sx1 = 0, sy0 = 0, sy1 = 0;
  p.gspa(sx0, sx1, sy0, sy1);  // the subpage, in mm
  const double width_mm = width * (x1 - x0) * (sx1 - sx0);
  const double height_mm = (y1 - y0) * (sy1 - sy0);
  PLFLT def = 0, ht = 0;
  p.gchr(def, ht);  // the current character height, in mm
  if (!(ht > 0.0)) return 1.0;
  double fit = 1.0;
  if (longest > 0)
    fit = std::min(fit, width_mm / (kCharacterWidth * ht * static_cast<double>(longest)));
  // A line of text takes about twice the character height.
  return std::min(fit, height_mm / (2.0 * ht * rows));
}

/// The figure's title: a strip of kTitleBandPx across the top, its text kTitleSize times the
/// panels' character height, or smaller to fit the strip.
constexpr double kTitleBandPx = 44.0;
constexpr double kTitleSize = 1.1;

/// The figure's shared legend in the band from y0 to y1 (page fractions) across the top: the
/// entries in a grid of legend_columns equal columns, each a line sample with its glyph and the
/// label after it, inside a frame. Laid out by hand rather than by pllegend, whose box and column
/// widths come from its own estimate of the text's size, which misses cairo's rendering of
/// several columns of long labels (text_fit sizes them here).
void draw_legend_band(plstream& p, const Figure& f, double y0, double y1, const TextSize& text) {
  const int count = static_cast<int>(f.legend.size());
  const int ncol = std::clamp(f.legend_columns > 0 ? f.legend_columns : count, 1, count);
  const int nrow = (count + ncol - 1) / ncol;
  const Cell top{0.02, 0.98, y0, y0 + 0.995 * (y1 - y0)};
  top.viewport(p, 0, 1, 0, 1);
  p.wind(0, 1, 0, 1);
  p.col0(9);
  p.lsty(1);
  p.width(1.0);
  const PLFLT fx[5] = {0.0, 1.0, 1.0, 0.0, 0.0}, fy[5] = {0.08, 0.08, 0.92, 0.92, 0.08};
  p.line(5, fx, fy);
  // The line sample's length: kSampleFraction of a column, at most kSampleMax of the band.
  constexpr double kSampleFraction = 0.12, kSampleMax = 0.05;
  const double column = 1.0 / ncol, sample = std::min(kSampleMax, kSampleFraction * column);
  // The labels a little larger than the panels' titles (the band is read first), unless the
  // longest one would not fit its column or the rows the band's height; the glyphs the size
  // they have on the curves.
  p.schr(0, kBandLabelSize * text.chr);
  std::size_t longest = 0;
  for (const Series& e : f.legend) longest = std::max(longest, characters(e.label));
  const double label_size =
      kBandLabelSize * text.chr * text_fit(p, longest, column - sample - 0.05, nrow);
  for (int k = 0; k < count; ++k) {
    const Series& s = f.legend[static_cast<std::size_t>(k)];
    const int r = k / ncol, c = k % ncol;
    const double y = 0.92 - 0.84 * (r + 0.5) / nrow;
    const double x0 = c * column + 0.02 * column + 0.01;
    p.col0(s.color);
    p.lsty(static_cast<PLINT>(s.style));
    p.width(1.6);
    p.join(x0, y, x0 + sample, y);
    p.lsty(1);
    if (!s.marker.empty()) {
      const PLFLT mx = x0 + 0.5 * sample, my = y;
      p.schr(0, text.chr);
      p.string(1, &mx, &my, s.marker.c_str());
    }
    p.schr(0, label_size);
    p.ptex(x0 + sample + 0.008, y, 1.0, 0.0, 0.0, s.label.c_str());
  }
  p.width(1.0);
  p.schr(0, text.chr);
}

/// The figure's title, centred in the strip from y0 (a page fraction) to the top.
void draw_title(plstream& p, const std::string& title, double y0, const TextSize& text) {
  const Cell strip{0.02, 0.98, y0, 1.0};
  strip.viewport(p, 0, 1, 0, 1);
  p.wind(0, 1, 0, 1);
  p.col0(1);
  p.schr(0, kTitleSize * text.chr);  // the size text_fit measures against
  p.schr(0, kTitleSize * text.chr * text_fit(p, characters(title), 0.96, 1));
  p.ptex(0.5, 0.5, 1.0, 0.0, 0.5, title.c_str());
  p.schr(0, text.chr);
}

/// Draws `f` on `device` into `file`, or (memcairo) into `rgb`: width·height 8-bit RGB
/// pixels, row by row from the top, on the background they already hold.
void render(const Figure& f, const char* device, const std::string& file,
            unsigned char* rgb = nullptr) {
  auto p = std::make_unique<plstream>();
  p->sdev(device);
  if (rgb != nullptr) {
    p->smem(f.width_px, f.height_px, rgb);
  } else {
    p->sfnam(file.c_str());
    const std::string geometry = std::to_string(f.width_px) + "x" + std::to_string(f.height_px);
    p->setopt("geometry", geometry.c_str());
  }
  set_palette(*p);
  p->init();
  p->adv(0);
  // One page, the panels placed by hand (so that a legend band can sit above them), with the
  // sizes PLplot gives rows·cols subpages.
  TextSize text;
  text.scale = f.rows > 1 ? 1.0 / std::sqrt(static_cast<double>(f.rows)) : 1.0;
  text.chr = (f.rows > 2 || f.cols > 2 ? 0.8 : 1.0) * text.scale;
  p->ssym(0, text.scale);
  p->smaj(0, text.scale);
  p->smin(0, text.scale);
  p->schr(0, text.chr);
  // From the top: the figure's title, the legend band, the panels.
  const double heading =
      f.title.empty() ? 0.0 : std::min(0.1, kTitleBandPx / static_cast<double>(f.height_px));
  const double band =
      f.legend.empty() ? 0.0 : std::min(0.3, f.legend_band_px / static_cast<double>(f.height_px));
  const double top = 1.0 - heading - band;
  const double h = top / f.rows, w = 1.0 / f.cols;
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const int r = static_cast<int>(i) / f.cols, c = static_cast<int>(i) % f.cols;
    draw_panel(*p, f.panels[i], text, {c * w, (c + 1) * w, top - (r + 1) * h, top - r * h},
               f.width_px);
  }
  if (!f.legend.empty()) draw_legend_band(*p, f, 1.0 - heading - band, 1.0 - heading, text);
  if (!f.title.empty()) draw_title(*p, f.title, 1.0 - heading, text);
  p.reset();  // plend1: the file is flushed and closed here
}

}  // namespace

/// Writes width·height 8-bit RGB pixels (rows from the top) to `file` as a PNG, each row
/// filtered by Up at zlib level kPngLevel: a plot's rows mostly repeat the row above, so that
/// compresses about as well as libpng's default (every filter tried on every row, level 6) in
/// a fraction of the time. Plain data only here: libpng reports errors by longjmp.
constexpr int kPngLevel = 3;
bool write_png_rgb(std::FILE* file, int width, int height, const unsigned char* rgb) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_filter(png, 0, PNG_FILTER_UP);
  png_set_compression_level(png, kPngLevel);
  png_write_info(png, info);
  for (int r = 0; r < height; ++r)
    png_write_row(png, rgb + static_cast<std::size_t>(r) * 3 * static_cast<std::size_t>(width));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

/// The PNG of `f`: drawn into memory on the page's background colour, then encoded.
void render_png(const Figure& f, const std::string& file) {
  std::vector<unsigned char> rgb(3 * static_cast<std::size_t>(f.width_px) *
                                 static_cast<std::size_t>(f.height_px));
  for (std::size_t k = 0; k < rgb.size(); ++k)
    rgb[k] = static_cast<unsigned char>(kPalette[0][k % 3]);
  render(f, "memcairo", file, rgb.data());
  std::FILE* out = std::fopen(file.c_str(), "wb");
  if (out == nullptr) return;  // the caller finds no file
  const bool ok = write_png_rgb(out, f.width_px, f.height_px, rgb.data());
  if (std::fclose(out) != 0 || !ok) std::remove(file.c_str());
}

void draw_figure(const Figure& f, const std::string& stem, FigureFormat format) {
  const bool png = format == FigureFormat::kPng;
  const char* ext = png ? ".png" : ".svg";
  const std::string target = stem + ext;
  const std::string tmp = stem + ".tmp." + std::to_string(::getpid()) + ext;
  if (png)
    render_png(f, tmp);
  else
    render(f, "svgcairo", tmp);
  std::error_code ec;
  if (!std::filesystem::exists(tmp, ec) || std::filesystem::file_size(tmp, ec) == 0) {
    std::remove(tmp.c_str());
    throw InvalidInput("cannot write figure, " + target);
  }
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InvalidInput("cannot rename figure into place (" + ec.message() + "), " + target);
  }
}

void draw_figure(const Figure& f, const std::string& stem) {
  for (FigureFormat format : {FigureFormat::kPng, FigureFormat::kSvg}) draw_figure(f, stem, format);
}

}  // namespace maglev::experiments
