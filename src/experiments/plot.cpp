#include "experiments/plot.h"

#include <plplot/plstream.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

#include "core/errors.h"
#include "core/number_text.h"

namespace maglev::experiments {

std::vector<double> decimate(const std::vector<double>& v, std::size_t factor) {
  if (factor <= 1) return v;
  std::vector<double> out;
  out.reserve(v.size() / factor + 1);
  for (std::size_t i = 0; i < v.size(); i += factor) out.push_back(v[i]);
  return out;
}

namespace {

void set_palette(plstream& p) {
  p.scol0(0, 255, 255, 255);  // background
  p.scol0(1, 0, 0, 0);
  p.scol0(2, 31, 119, 180);
  p.scol0(3, 214, 39, 40);
  p.scol0(4, 44, 160, 44);
  p.scol0(5, 255, 127, 14);
  p.scol0(6, 148, 103, 189);
  p.scol0(7, 127, 127, 127);
  p.scol0(8, 23, 190, 207);
  p.scol0(9, 200, 200, 200);  // grid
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

void draw_legend(plstream& p, const Panel& panel, double chr, PLINT position, double size);

void draw_panel(plstream& p, const Panel& panel, double chr) {
  if (panel.legend_only) {
    p.adv(0);
    p.vpor(0.05, 0.95, 0.05, 0.95);
    p.wind(0, 1, 0, 1);
    draw_legend(p, panel, chr, PL_POSITION_TOP | PL_POSITION_INSIDE, 1.3);
    return;
  }
  Range xr, yr;
  for (const auto& s : panel.series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (usable(s.x[i], panel.log_x) && usable(s.y[i], panel.log_y)) {
        xr.add(tx(s.x[i], panel.log_x));
        yr.add(tx(s.y[i], panel.log_y));
      }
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
  bool markers = false;
  for (const auto& s : panel.series) markers = markers || s.markers;
  if (markers) {  // a symbol on the frame would be cut in half
    const double xpad = 0.04 * (xr.hi - xr.lo);
    xr.lo -= xpad;
    xr.hi += xpad;
  }
  const auto x_ticks = panel.x_ticks.empty() && panel.log_x ? log_ticks(xr) : panel.x_ticks;
  const auto y_ticks = panel.y_ticks.empty() && panel.log_y ? log_ticks(yr) : panel.y_ticks;
  const bool own_x = !x_ticks.empty(), own_y = !y_ticks.empty();
  p.adv(0);
  // A legend goes outside, right of the axes, so that it never hides data; the left margin
  // leaves room for the y label in narrow multi-panel figures.
  p.vpor(0.20, panel.legend_outside ? 0.56 : 0.95, 0.15, 0.88);
  p.wind(xr.lo, xr.hi, yr.lo, yr.hi);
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
  for (const auto& [v, text] : x_ticks) {
    const double x = tx(v, panel.log_x);
    if (!(x >= xr.lo && x <= xr.hi)) continue;
    p.col0(9);
    p.join(x, yr.lo, x, yr.hi);
    p.col0(1);
    p.mtex("b", 1.6, (x - xr.lo) / (xr.hi - xr.lo), 0.5, text.c_str());
  }
  for (const auto& [v, text] : y_ticks) {
    const double y = tx(v, panel.log_y);
    if (!(y >= yr.lo && y <= yr.hi)) continue;
    p.col0(9);
    p.join(xr.lo, y, xr.hi, y);
    p.col0(1);
    p.mtex("lv", 0.6, (y - yr.lo) / (yr.hi - yr.lo), 1.0, text.c_str());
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
    p.line(static_cast<PLINT>(x.size()), x.data(), y.data());
    if (s.markers) p.poin(static_cast<PLINT>(x.size()), x.data(), y.data(), 17);
  }
  p.lsty(1);
  p.width(1.0);
  if (panel.legend && !panel.series.empty())
    draw_legend(p, panel, chr,
                panel.legend_outside ? PL_POSITION_RIGHT | PL_POSITION_OUTSIDE
                                     : PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE,
                0.55);
}

void draw_legend(plstream& p, const Panel& panel, double chr, PLINT position, double size) {
  if (panel.series.empty()) return;
  const auto n = static_cast<PLINT>(panel.series.size());
  std::vector<PLINT> opt(static_cast<std::size_t>(n)), colors(static_cast<std::size_t>(n)),
      styles(static_cast<std::size_t>(n)), sym_colors(static_cast<std::size_t>(n)),
      sym_numbers(static_cast<std::size_t>(n));
  std::vector<PLFLT> widths(static_cast<std::size_t>(n), 1.6),
      sym_scales(static_cast<std::size_t>(n), 1.0);
  std::vector<const char*> text(static_cast<std::size_t>(n)), symbols(static_cast<std::size_t>(n));
  for (PLINT i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Series& s = panel.series[k];
    opt[k] = PL_LEGEND_LINE | (s.markers ? PL_LEGEND_SYMBOL : 0);
    colors[k] = s.color;
    styles[k] = static_cast<PLINT>(s.style);
    sym_colors[k] = s.color;
    sym_numbers[k] = 1;
    text[k] = s.label.c_str();
    symbols[k] = "#(728)";
  }
  PLFLT w = 0, h = 0;
  p.schr(0, size);
  p.legend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, 0.02, 0.02, 0.05, 0, 1,
           1, 0, 0, n, opt.data(), 0.6, 0.5, 1.5, 0.0, colors.data(), text.data(), nullptr, nullptr,
           nullptr, nullptr, colors.data(), styles.data(), widths.data(), sym_colors.data(),
           sym_scales.data(), sym_numbers.data(), symbols.data());
  p.schr(0, chr);
}

void render(const Figure& f, const char* device, const std::string& file) {
  auto p = std::make_unique<plstream>();
  p->sdev(device);
  p->sfnam(file.c_str());
  const std::string geometry = std::to_string(f.width_px) + "x" + std::to_string(f.height_px);
  p->setopt("geometry", geometry.c_str());
  set_palette(*p);
  p->init();
  p->ssub(f.cols, f.rows);
  const double chr = f.rows > 2 || f.cols > 2 ? 0.8 : 1.0;
  p->schr(0, chr);
  for (const Panel& panel : f.panels) draw_panel(*p, panel, chr);
  p.reset();  // plend1: the file is flushed and closed here
}

}  // namespace

void draw_figure(const Figure& f, const std::string& stem) {
  for (const auto& [device, ext] : {std::pair{"pngcairo", ".png"}, std::pair{"svgcairo", ".svg"}}) {
    const std::string target = stem + ext;
    const std::string tmp = stem + ".tmp." + std::to_string(::getpid()) + ext;
    render(f, device, tmp);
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
}

}  // namespace maglev::experiments
