#pragma once
// Plot furniture shared by the images: rectangles, linear and log scales with "nice" ticks,
// framed axes with grid and tick labels, and legends.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tools/render/canvas.hpp"

namespace afrlio::tools {

struct Rect {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;  // image pixels, y down
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  bool contains(double x, double y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

// Maps data values onto a pixel interval (px0 for lo, px1 for hi; px1 < px0 for a y axis).
struct Scale {
  double lo = 0.0, hi = 1.0;
  double px0 = 0.0, px1 = 1.0;
  bool log = false;  // log10 scale; lo and hi must be > 0
  double to_px(double v) const;
};

// About `target` evenly spaced round values (1, 2 or 5 times a power of ten) covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target);
// The round step nice_ticks uses.
double nice_step(double lo, double hi, int target);
// Powers of ten within [lo, hi] (lo > 0).
std::vector<double> log_ticks(double lo, double hi);
// A tick label with as many decimals as `step` needs ("0.25", "10", "1e-03" for log ticks).
std::string format_number(double v, double step);
// `v` with exactly `decimals` decimals ("%.*f"), for labels and titles.
std::string format_fixed(double v, int decimals);

struct AxesStyle {
  std::string x_label, y_label;
  bool x_tick_labels = true;
  double font_size = 17.0;
};

// Fills `area` white, draws grid lines at the ticks, the frame, tick labels left of and below
// the frame, and the axis labels.
void draw_axes(Canvas& canvas, const Rect& area, const Scale& x, const Scale& y,
               const AxesStyle& style);

struct LegendEntry {
  std::string label;
  std::function<void(Canvas&, const Eigen::Vector2d& centre)> swatch;  // drawn in a 36 x 20 box
};

// A framed legend whose top-left corner is (x, y); returns its rectangle.
Rect draw_legend(Canvas& canvas, double x, double y, const std::vector<LegendEntry>& entries,
                 double font_size, const std::string& title = {});

// A legend's size before it is drawn (to right-align it).
Eigen::Vector2d legend_size(Canvas& canvas, const std::vector<LegendEntry>& entries,
                            double font_size, const std::string& title = {});

// A one-line legend without a frame whose right end is at x_right, centred on y (for the space
// above a panel); returns its width.
double draw_legend_row(Canvas& canvas, double x_right, double y,
                       const std::vector<LegendEntry>& entries, double font_size);

// Swatches.
LegendEntry line_entry(std::string label, Rgba colour, double width, Dash dash = {});
LegendEntry disc_entry(std::string label, Rgba colour, double radius);
LegendEntry box_entry(std::string label, Rgba fill, Rgba edge);

}  // namespace afrlio::tools
