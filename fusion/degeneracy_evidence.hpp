#pragma once
// The normal scatter of the geometric degeneracy test (fusion/degradation_detector.hpp): the
// estimator's version of the simulator's truth H = (1/N) sum n_i n_i^T over every return
// (sim/lidar_degradation.hpp), from the current scan.
//
// Each point's plane is fitted to its neighbours in the scan itself, so that the test describes
// what the LiDAR sees now (entering a tunnel, the walls ahead are not mapped yet while the
// structures behind still are; LidarPlaneModel::scan_normal_scatter). Two things made the
// scan-only k = 5 scatter read ~0 along an open road whose only surfaces facing along it are far
// walls (tunnel_gnss 9.5-13.2 s: the truth 0.022 > 0.01, a false switch to radar):
//  - far walls: a VLP-16 samples them along its rings, 2 deg apart (1.7 m at 49 m): the five
//    nearest scan points of a far point lie on ONE ring, a line, and no plane is found. A point
//    at least far_range away whose five neighbours make no plane is fitted again to
//    wide_neighbours scan points within wide_angle * range: enough to reach the rings above and
//    below (a wall seen across three rings is a plane; a ring alone, or far ground along one
//    ring, is still a line and still rejected).
//  - weighting: the truth counts every return, the downsampled scan one point per 0.5 m voxel,
//    so a far wall voxel (one or two returns) weighs as much as a near ground voxel (tens).
//    With the wide fits alone the estimate read 2-3x the truth at a tunnel's entrance (late
//    switch) and 10x on the open road. Each fitted normal is weighted by the number of raw
//    returns in its voxel (the downsampler counts them), which is the truth's weighting.
// The weighted scatter is faithful to what the LiDAR returns, the truth to what it would return
// in clear air: approaching smoke, the walls hidden behind the smoke front count for the truth
// only, and the weighted estimate read 0.001-0.009 where the truth said 0.018 (smoke scene 6-10 s).
// The odometry therefore also keeps the unweighted five-neighbour scatter of the same fits
// (scan_only, the test before) and calls a frame healthy if either says so
// (OdometryConfig::degeneracy_keep_scan_only).
// Wall feet and other edges: the downsampled scan is a lattice of voxel centroids, and a few
// centroids of two surfaces can lie in one plane that neither surface is: at a wall's foot, the
// wall's column and the ground's row of one lattice slice (a plane across the foot, its normal
// along it), or a ground ring's arc and the wall column where the arc meets the wall. Along a
// corridor whose axis is the sensor's x each such plane adds a normal along the axis, weighted by
// its returns: on mixed_dynamic's corridor (the truth below 1e-3) the three largest terms along
// the weakest direction at 53.0 s were foot voxels 3 m away (0.8% of the weight each; the
// estimate 0.031, median 0.013 over the corridor) and the switch to radar came 6 s late. The raw
// returns tell the surfaces apart where the centroids cannot. Given the downsampler's leaves
// (VoxelDownsampler's track_spread):
//  - a point whose own voxel holds at least leaf_min_returns raw returns spread in two directions
//    (the middle spread at least leaf_min_spread, planarity as below) takes its normal from them,
//    and none when they are thicker than the range noise makes a plane (leaf_noise_factor x
//    range_sigma x |n . ray|, at least leaf_min_rms: two surfaces, the foot itself). On a
//    simulated VLP-16 scan of a corridor (tests/ieskf/test_degeneracy_evidence.cpp) the plane
//    voxels' RMS is at most 1.1 x that noise, 0.57 x by the median; the foot voxels read up to 2.7 x;
//  - the neighbourhood fit (five neighbours, wide) of any other point with at least
//    leaf_min_returns returns stands only if the raw returns of the voxels it was fitted to lie on
//    it: their spread along its normal within their voxels, pooled by returns, within the same
//    noise. A wall's returns spread along the wall by the voxel's width (0.14 m RMS for 0.5 m),
//    across a plane through its foot. Sparser points (far surfaces) keep their fits untested.
// The test scene's along-axis eigenvalue: 0.0075 without the leaves, 0.00003 with them. What it
// costs: an edge voxel holds the returns of two surfaces and gives no normal, so a surface
// narrower than a voxel is lost: approaching demo's tunnel portal (a 0.5 m rim facing the road,
// the truth 0.03-0.08 at 39-45 s) the estimate reads below 0.01 in 11 frames (2 before).
// Optionally (use_map) a far point neither fit finds takes its plane from the LiDAR map at the
// updated pose (the map holds far walls from many poses); off by default: on tunnel_gnss the
// wide fit leaves nothing the map could fit.
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fusion/ieskf_config.hpp"
#include "fusion/voxel_map.hpp"

namespace afrlio::fusion {

struct DegeneracyScatterConfig {
  // Neighbourhoods within the scan (the threshold was calibrated on k = 5, fusion/odometry.hpp).
  PointToPlaneConfig scan_fit;
  double min_planarity = 0.1;  // l_mid / l_max of a neighbourhood (fusion/odometry_lidar_model.hpp)
  // Points at least this far from the sensor whose scan neighbourhood is no plane are fitted
  // again (wide, then the map); near ones are edges, poles or clutter, not sparse walls.
  double far_range = 20.0;  // m
  int wide_neighbours = 16;  // 0: no wide fit
  double wide_angle = 0.06;  // rad (3.4 deg: past the next ring, 2 deg away, off-centre too)
  double max_weight = 1e9;   // a voxel weighs at most this many returns
  double weight_exponent = 1.0;  // weight = returns^exponent
  bool use_map = false;
  PointToPlaneConfig map_fit;  // used with use_map (k, distances, elevation-spread test)
  int stride = 3;  // every stride-th point is fitted (a ratio of sums: a subsample estimates it)
  // The tests on the voxels' raw returns (used when the leaves are given; see above).
  int leaf_min_returns = 10;
  double leaf_min_spread = 0.05;   // m, the middle axis's standard deviation
  double leaf_noise_factor = 1.5;  // a voxel plane's RMS at most this x range_sigma x |n . ray|
  double leaf_min_rms = 0.01;      // m, and at least this (the range quantisation, the fit)
};

struct DegeneracyScatter {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();  // sum w n n^T less the fit noise, sensor frame
  // The same over the five-neighbour scan fits alone, unweighted (LidarPlaneModel::scan_normal_scatter).
  Eigen::Matrix3d scan_only = Eigen::Matrix3d::Zero();
  int tested = 0;       // points tested (every stride-th)
  int scan_planes = 0;  // fitted to their five nearest scan points
  int wide_planes = 0;  // far points fitted to the wider scan neighbourhood
  int map_planes = 0;   // far points fitted within the map
  int leaf_planes = 0;  // fitted to the raw returns of their own voxel
  int leaf_edges = 0;   // voxels of two surfaces (no normal)
  int off_surface = 0;  // neighbourhood fits the raw returns do not lie on (dropped)
};

// points_sensor: the downsampled scan in the sensor frame, also held by scan_map (sensor frame);
// returns: per point of points_sensor, the raw returns in its scan voxel (the weights, e.g.
// VoxelDownsampler::count_at; empty: every point weighs 1); lidar_map in the world frame, with
// the sensor's pose T_world_sensor (only with use_map); leaves: the downsampler that made
// points_sensor (its output, in order) with track_spread, for the raw returns' tests above
// (nullptr: none). Throws std::invalid_argument for a bad config, a returns span of another size
// or leaves without track_spread or of another size.
DegeneracyScatter degeneracy_normal_scatter(const VoxelMap& scan_map, std::span<const Eigen::Vector3d> points_sensor,
                                            std::span<const double> returns, const VoxelMap& lidar_map,
                                            const Eigen::Isometry3d& T_world_sensor,
                                            const DegeneracyScatterConfig& config,
                                            const VoxelDownsampler* leaves = nullptr);

}  // namespace afrlio::fusion
