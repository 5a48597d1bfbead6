#include "fusion/dbscan.hpp"

#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <nanoflann.hpp>

namespace afrlio::fusion {
namespace {

struct Cloud {
  std::span<const Eigen::Vector3d> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return pts[i][static_cast<int>(dim)]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud,
                                                 3, std::uint32_t>;

// Collects the neighbourhood of one query with the exact predicate (<= eps, speed gate). The tree
// prunes with a slightly larger radius so that rounding never drops a neighbour at exactly eps.
class NeighbourSet {
 public:
  NeighbourSet(std::span<const Eigen::Vector3d> pts, std::span<const double> speeds, double eps,
               double eps_speed, std::vector<std::uint32_t>& out)
      : pts_(pts), speeds_(speeds), eps2_(eps * eps), eps_speed_(eps_speed),
        search_radius_(eps * eps * (1.0 + 1e-9) + 1e-12), out_(out) {}

  void reset(std::size_t query) {
    query_ = query;
    out_.clear();
  }
  std::size_t size() const { return out_.size(); }
  bool full() const { return true; }
  double worstDist() const { return search_radius_; }
  bool addPoint(double, std::uint32_t index) {
    if (dbscan_squared_distance(pts_[query_], pts_[index]) > eps2_) return true;
    if (!speeds_.empty() && !(std::abs(speeds_[query_] - speeds_[index]) <= eps_speed_)) return true;
    out_.push_back(index);
    return true;
  }

 private:
  std::span<const Eigen::Vector3d> pts_;
  std::span<const double> speeds_;
  double eps2_, eps_speed_, search_radius_;
  std::size_t query_ = 0;
  std::vector<std::uint32_t>& out_;
};

void check_input(std::span<const Eigen::Vector3d> points, std::span<const double> speeds,
                 const DbscanConfig& c) {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  std::ostringstream os;
  if (!(c.eps > 0.0) || !std::isfinite(c.eps)) {
    os << "DbscanConfig.eps = " << c.eps << " must be positive and finite";
    fail(os.str());
  }
  if (c.min_points < 1) {
    os << "DbscanConfig.min_points = " << c.min_points << " must be at least 1";
    fail(os.str());
  }
  if (!(c.eps_speed > 0.0)) {
    os << "DbscanConfig.eps_speed = " << c.eps_speed << " must be positive (infinity disables it)";
    fail(os.str());
  }
  if (!speeds.empty() && speeds.size() != points.size()) {
    os << "dbscan speeds has " << speeds.size() << " values for " << points.size() << " points";
    fail(os.str());
  }
  if (points.size() > std::numeric_limits<std::uint32_t>::max()) fail("dbscan: too many points");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite() || (!speeds.empty() && !std::isfinite(speeds[i]))) {
      os << "dbscan point " << i << " is not finite";
      fail(os.str());
    }
  }
}

}  // namespace

DbscanResult dbscan(std::span<const Eigen::Vector3d> points, std::span<const double> speeds,
                    const DbscanConfig& config) {
  check_input(points, speeds, config);
  const std::size_t n = points.size();
  DbscanResult out;
  out.cluster.assign(n, kDbscanNoise);
  out.core.assign(n, 0);
  if (n == 0) return out;

  // All neighbourhoods once, in compressed rows (each query costs one tree search).
  const Cloud cloud{points};
  Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  std::vector<std::uint32_t> offsets(n + 1, 0), neighbours, buffer;
  neighbours.reserve(n * 4);
  NeighbourSet set(points, speeds, config.eps, config.eps_speed, buffer);
  for (std::size_t i = 0; i < n; ++i) {
    set.reset(i);
    tree.findNeighbors(set, points[i].data(), nanoflann::SearchParams(32, 0.f, false));
    neighbours.insert(neighbours.end(), buffer.begin(), buffer.end());
    offsets[i + 1] = static_cast<std::uint32_t>(neighbours.size());
    out.core[i] = buffer.size() >= static_cast<std::size_t>(config.min_points) ? 1 : 0;
  }

  // Grow clusters from core points in index order; a point keeps the first cluster reaching it.
  constexpr int kUnclassified = -2;
  std::vector<int>& assigned = out.cluster;
  std::fill(assigned.begin(), assigned.end(), kUnclassified);
  std::vector<std::uint32_t> seeds;
  seeds.reserve(n);
  for (std::size_t p = 0; p < n; ++p) {
    if (assigned[p] != kUnclassified) continue;
    if (!out.core[p]) {
      assigned[p] = kDbscanNoise;  // may become a border point of a later cluster
      continue;
    }
    const int id = out.num_clusters++;
    assigned[p] = id;
    seeds.assign(1, static_cast<std::uint32_t>(p));
    for (std::size_t s = 0; s < seeds.size(); ++s) {
      const std::uint32_t q = seeds[s];
      if (!out.core[q]) continue;  // border points do not expand
      for (std::uint32_t k = offsets[q]; k < offsets[q + 1]; ++k) {
        const std::uint32_t r = neighbours[k];
        if (assigned[r] == kUnclassified) {
          assigned[r] = id;
          seeds.push_back(r);
        } else if (assigned[r] == kDbscanNoise) {
          assigned[r] = id;  // noise so far, border of this cluster now
        }
      }
    }
  }
  return out;
}

}  // namespace afrlio::fusion
