#include "tools/render/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tools/render/palette.hpp"

namespace afrlio::tools {
namespace {

constexpr Rgba kGridLine{232, 232, 232};
constexpr double kSwatchWidth = 36.0;

}  // namespace

double Scale::to_px(double v) const {
  double a = lo, b = hi, u = v;
  if (log) {
    a = std::log10(lo);
    b = std::log10(hi);
    u = std::log10(std::max(v, 1e-300));
  }
  if (!(b != a)) return 0.5 * (px0 + px1);
  return px0 + (u - a) / (b - a) * (px1 - px0);
}

double nice_step(double lo, double hi, int target) {
  const double range = hi - lo;
  if (!(range > 0.0) || !std::isfinite(range)) return 1.0;
  const double raw = range / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double nice = f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0;
  return nice * mag;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  const double step = nice_step(lo, hi, target);
  if (!(hi > lo)) return ticks;
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first;; k += 1.0) {
    const double v = k * step;
    if (v > hi + 1e-9 * step) break;
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
    if (ticks.size() > 200) break;
  }
  return ticks;
}

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> ticks;
  if (!(lo > 0.0) || !(hi > lo)) return ticks;
  for (int k = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
       k <= static_cast<int>(std::floor(std::log10(hi) + 1e-9)); ++k)
    ticks.push_back(std::pow(10.0, k));
  return ticks;
}

std::string format_number(double v, double step) {
  char buf[64];
  if (!std::isfinite(v)) return "n/a";
  if (v != 0.0 && (std::abs(v) >= 1e6 || std::abs(v) < 1e-3)) {
    std::snprintf(buf, sizeof buf, "%.0e", v);
    return buf;
  }
  const int decimals =
      std::clamp(static_cast<int>(-std::floor(std::log10(std::abs(step)) + 1e-9)), 0, 6);
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v == 0.0 ? 0.0 : v);
  return buf;
}

std::string format_fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void draw_axes(Canvas& c, const Rect& a, const Scale& x, const Scale& y, const AxesStyle& st) {
  c.fill_rect(a.x0, a.y0, a.x1, a.y1, Rgba(255, 255, 255));
  const int nx = std::max(2, static_cast<int>(a.width() / 140.0));
  const int ny = std::max(2, static_cast<int>(a.height() / 60.0));
  const std::vector<double> xt = x.log ? log_ticks(x.lo, x.hi) : nice_ticks(x.lo, x.hi, nx);
  const std::vector<double> yt = y.log ? log_ticks(y.lo, y.hi) : nice_ticks(y.lo, y.hi, ny);
  const double xstep = x.log ? 1.0 : nice_step(x.lo, x.hi, nx);
  const double ystep = y.log ? 1.0 : nice_step(y.lo, y.hi, ny);
  for (const double v : xt) {
    const double px = x.to_px(v);
    c.fill_rect(px - 0.5, a.y0, px + 0.5, a.y1, kGridLine);
  }
  for (const double v : yt) {
    const double py = y.to_px(v);
    c.fill_rect(a.x0, py - 0.5, a.x1, py + 0.5, kGridLine);
  }
  c.stroke_rect(a.x0, a.y0, a.x1, a.y1, 1.5, palette::kFrame);
  TextStyle label;
  label.size = st.font_size;
  label.colour = palette::kText;
  if (st.x_tick_labels) {
    label.h = HAlign::kCenter;
    label.v = VAlign::kTop;
    for (const double v : xt) {
      const double px = x.to_px(v);
      c.fill_rect(px - 0.75, a.y1, px + 0.75, a.y1 + 6.0, palette::kFrame);
      c.text(format_number(v, x.log ? v : xstep), px, a.y1 + 8.0, label);
    }
  }
  label.h = HAlign::kRight;
  label.v = VAlign::kMiddle;
  for (const double v : yt) {
    const double py = y.to_px(v);
    c.fill_rect(a.x0 - 6.0, py - 0.75, a.x0, py + 0.75, palette::kFrame);
    c.text(format_number(v, y.log ? v : ystep), a.x0 - 9.0, py, label);
  }
  if (!st.x_label.empty() && st.x_tick_labels) {
    TextStyle t = label;
    t.h = HAlign::kCenter;
    t.v = VAlign::kTop;
    c.text(st.x_label, 0.5 * (a.x0 + a.x1), a.y1 + 12.0 + 1.3 * st.font_size, t);
  }
  if (!st.y_label.empty()) {
    TextStyle t = label;
    t.h = HAlign::kCenter;
    t.v = VAlign::kBottom;
    t.vertical = true;
    double widest = 0.0;
    for (const double v : yt)
      widest = std::max(widest, static_cast<double>(
                                    c.measure(format_number(v, y.log ? v : ystep), st.font_size).width));
    c.text(st.y_label, a.x0 - 16.0 - widest, 0.5 * (a.y0 + a.y1), t);
  }
}

Eigen::Vector2d legend_size(Canvas& c, const std::vector<LegendEntry>& entries, double font_size,
                            const std::string& title) {
  const double pad = 0.7 * font_size, row = 1.6 * font_size;
  double w = 0.0;
  for (const auto& e : entries) w = std::max(w, static_cast<double>(c.measure(e.label, font_size).width));
  w += kSwatchWidth + 0.6 * font_size;
  double h = row * static_cast<double>(entries.size());
  if (!title.empty()) {
    w = std::max(w, static_cast<double>(c.measure(title, font_size, FontWeight::kBold).width));
    h += row;
  }
  return {w + 2.0 * pad, h + 2.0 * pad - 0.3 * font_size};
}

Rect draw_legend(Canvas& c, double x, double y, const std::vector<LegendEntry>& entries,
                 double font_size, const std::string& title) {
  const Eigen::Vector2d size = legend_size(c, entries, font_size, title);
  const Rect box{x, y, x + size.x(), y + size.y()};
  c.fill_rect(box.x0, box.y0, box.x1, box.y1, Rgba(255, 255, 255, 235));
  c.stroke_rect(box.x0, box.y0, box.x1, box.y1, 1.0, Rgba(150, 150, 150));
  const double pad = 0.7 * font_size, row = 1.6 * font_size;
  double cy = y + pad + 0.5 * row - 0.15 * font_size;
  TextStyle t;
  t.size = font_size;
  t.colour = palette::kText;
  t.v = VAlign::kMiddle;
  if (!title.empty()) {
    TextStyle bold = t;
    bold.weight = FontWeight::kBold;
    c.text(title, x + pad, cy, bold);
    cy += row;
  }
  for (const auto& e : entries) {
    if (e.swatch) e.swatch(c, {x + pad + 0.5 * kSwatchWidth, cy});
    c.text(e.label, x + pad + kSwatchWidth + 0.6 * font_size, cy, t);
    cy += row;
  }
  return box;
}

double draw_legend_row(Canvas& c, double x_right, double y, const std::vector<LegendEntry>& entries,
                       double font_size) {
  const double gap = 1.4 * font_size, label_gap = 0.5 * font_size;
  double width = 0.0;
  for (const auto& e : entries)
    width += kSwatchWidth + label_gap + c.measure(e.label, font_size).width + gap;
  width -= gap;
  double x = x_right - width;
  TextStyle t;
  t.size = font_size;
  t.colour = palette::kText;
  t.v = VAlign::kMiddle;
  for (const auto& e : entries) {
    if (e.swatch) e.swatch(c, {x + 0.5 * kSwatchWidth, y});
    x += kSwatchWidth + label_gap;
    x += c.text(e.label, x, y, t).width + gap;
  }
  return width;
}

LegendEntry line_entry(std::string label, Rgba colour, double width, Dash dash) {
  return {std::move(label), [colour, width, dash](Canvas& c, const Eigen::Vector2d& p) {
            c.stroke({p + Eigen::Vector2d(-0.5 * kSwatchWidth + 3.0, 0.0),
                      p + Eigen::Vector2d(0.5 * kSwatchWidth - 3.0, 0.0)},
                     width, colour, false, dash);
          }};
}

LegendEntry disc_entry(std::string label, Rgba colour, double radius) {
  return {std::move(label),
          [colour, radius](Canvas& c, const Eigen::Vector2d& p) { c.disc(p, radius, colour); }};
}

LegendEntry box_entry(std::string label, Rgba fill, Rgba edge) {
  return {std::move(label), [fill, edge](Canvas& c, const Eigen::Vector2d& p) {
            c.fill_rect(p.x() - 14.0, p.y() - 8.0, p.x() + 14.0, p.y() + 8.0, fill);
            c.stroke_rect(p.x() - 14.0, p.y() - 8.0, p.x() + 14.0, p.y() + 8.0, 1.5, edge);
          }};
}

}  // namespace afrlio::tools
