#include "tools/render/tessellate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace afrlio::tools::tessellate {

int circle_sides(double radius_fb) {
  return std::clamp(static_cast<int>(std::ceil(2.2 * std::sqrt(std::max(radius_fb, 0.0)) * 3.0)),
                    8, 96);
}

void push(std::vector<float>& xy, const Eigen::Vector2d& p) {
  xy.push_back(static_cast<float>(p.x()));
  xy.push_back(static_cast<float>(p.y()));
}

void push_disc(std::vector<float>& xy, const Eigen::Vector2d& c, double r, int sides) {
  Eigen::Vector2d prev = c + Eigen::Vector2d(r, 0.0);
  for (int k = 1; k <= sides; ++k) {
    const double a = 2.0 * std::numbers::pi * k / sides;
    const Eigen::Vector2d next = c + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    push(xy, c);
    push(xy, prev);
    push(xy, next);
    prev = next;
  }
}

void push_quad(std::vector<float>& xy, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
               const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  push(xy, a);
  push(xy, b);
  push(xy, c);
  push(xy, a);
  push(xy, c);
  push(xy, d);
}

std::vector<std::vector<Eigen::Vector2d>> dashes(const std::vector<Eigen::Vector2d>& pts, Dash dash) {
  if (dash.on <= 0.0 || dash.off <= 0.0) return {pts};
  std::vector<std::vector<Eigen::Vector2d>> out;
  std::vector<Eigen::Vector2d> current{pts.front()};
  bool on = true;
  double left = dash.on;  // length left in the current dash or gap
  for (std::size_t i = 1; i < pts.size(); ++i) {
    Eigen::Vector2d a = pts[i - 1];
    const Eigen::Vector2d b = pts[i];
    double seg = (b - a).norm();
    while (seg > left) {
      const Eigen::Vector2d cut = a + (b - a) * (left / seg);
      if (on) {
        current.push_back(cut);
        out.push_back(std::move(current));
        current.clear();
      } else {
        current = {cut};
      }
      seg -= left;
      a = cut;
      on = !on;
      left = on ? dash.on : dash.off;
    }
    left -= seg;
    if (on) current.push_back(b);
  }
  if (on && current.size() >= 2) out.push_back(std::move(current));
  return out;
}

}  // namespace afrlio::tools::tessellate
