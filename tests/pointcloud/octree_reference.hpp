// Test-only brute-force reference of the §7.2 octree (independent of the Morton machinery).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <gkc/pointcloud/octree.hpp>
#include <map>
#include <vector>

namespace gkc_test {
struct RefLeaf {
  int level;
  std::vector<int> points;  // sorted input indices
  std::array<double, 3> mean;
  double side;
};

// Naive §7.2 recursion (depth direction z only): population std of z over the node's points, children by comparing with
// the cube's mid-planes, every computation in double and independent of the Morton machinery.
inline void ref_split(const std::vector<std::array<double, 3>>& p, const std::vector<int>& idx, std::array<double, 3> o,
               double side, int level, double eta, int max_level, std::vector<RefLeaf>& out) {
  if (idx.empty()) return;
  double m = 0;
  for (int i : idx) m += p[i][2];
  m /= double(idx.size());
  double v = 0;
  for (int i : idx) v += (p[i][2] - m) * (p[i][2] - m);
  v /= double(idx.size());
  if (level < max_level && std::sqrt(v) > eta) {
    const double h = side / 2;
    std::vector<int> child[8];
    for (int i : idx) {
      int oct = 0;
      for (int a = 0; a < 3; ++a) oct |= (p[i][a] >= o[a] + h ? 1 : 0) << a;
      child[oct].push_back(i);
    }
    for (int c = 0; c < 8; ++c) {
      std::array<double, 3> co = o;
      for (int a = 0; a < 3; ++a) co[a] += ((c >> a) & 1) * h;
      ref_split(p, child[c], co, h, level + 1, eta, max_level, out);
    }
    return;
  }
  RefLeaf leaf{level, idx, {0, 0, 0}, side};
  for (int i : idx)
    for (int a = 0; a < 3; ++a) leaf.mean[a] += p[i][a];
  for (int a = 0; a < 3; ++a) leaf.mean[a] /= double(idx.size());
  std::sort(leaf.points.begin(), leaf.points.end());
  out.push_back(leaf);
}

template <class Scalar>
std::vector<RefLeaf> reference_partition(const gkc::Points3<Scalar>& pts, const gkc::OctreeOptions<Scalar>& opt) {
  std::vector<std::array<double, 3>> p(std::size_t(pts.cols()));
  std::vector<int> idx;
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (Eigen::Index i = 0; i < pts.cols(); ++i) {
    for (int a = 0; a < 3; ++a) p[std::size_t(i)][std::size_t(a)] = double(pts(a, i));
    if (!pts.col(i).allFinite()) continue;
    idx.push_back(int(i));
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[i][a]);
      hi[a] = std::max(hi[a], p[i][a]);
    }
  }
  const double side = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], double(opt.min_root_side)});
  std::array<double, 3> o;
  for (int a = 0; a < 3; ++a) o[a] = 0.5 * (lo[a] + hi[a]) - 0.5 * side;
  std::vector<RefLeaf> out;
  ref_split(p, idx, o, side, 0, double(opt.eta_depth), opt.max_level, out);
  return out;
}


/// Checks an octree_partition(..., assign_points = true) result against the reference leaf by
/// leaf (same points, level, mean to a relative tol, σ² = (side/2)²) and the dropped-leaf
/// bookkeeping.
template <class Scalar>
void check_against_reference(const gkc::Points3<Scalar>& pts, const gkc::OctreeOptions<Scalar>& opt,
                             const gkc::OctreeResult<Scalar>& res, double tol) {
  const auto ref = reference_partition(pts, opt);
  std::vector<std::vector<int>> members(std::size_t(res.size()));
  for (Eigen::Index i = 0; i < pts.cols(); ++i)
    if (res.point_leaf[i] >= 0) members[std::size_t(res.point_leaf[i])].push_back(int(i));
  std::map<int, const RefLeaf*> by_first;  // reference leaves keyed by their smallest point
  Eigen::Index ref_kept = 0, ref_dropped_points = 0;
  for (const RefLeaf& l : ref) {
    if (int(l.points.size()) >= opt.min_points) {
      by_first[l.points.front()] = &l;
      ++ref_kept;
    } else {
      ref_dropped_points += Eigen::Index(l.points.size());
    }
  }
  REQUIRE(res.size() == ref_kept);
  CHECK(res.dropped_leaves == Eigen::Index(ref.size()) - ref_kept);
  CHECK(res.dropped_points == ref_dropped_points);
  int bad = 0;
  for (Eigen::Index j = 0; j < res.size(); ++j) {
    const auto& mem = members[std::size_t(j)];
    const auto it = mem.empty() ? by_first.end() : by_first.find(mem.front());
    if (it == by_first.end() || mem != it->second->points || res.levels[j] != it->second->level ||
        res.point_counts[j] != int(it->second->points.size())) {
      ++bad;
      continue;
    }
    const RefLeaf& l = *it->second;
    for (int a = 0; a < 3; ++a) bad += std::abs(double(res.gaussians.means(a, j)) - l.mean[a]) <= tol * (1 + std::abs(l.mean[a])) ? 0 : 1;
    bad += std::abs(double(res.gaussians.variances[j]) - l.side * l.side / 4) <= tol * l.side * l.side / 4 ? 0 : 1;
    CHECK(res.gaussians.weights[j] == Scalar(1));
  }
  CHECK(bad == 0);
}

}  // namespace gkc_test
