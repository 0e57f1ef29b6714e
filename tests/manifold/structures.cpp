#include <catch2/catch.hpp>
#include <gkc/manifold/structures.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

namespace {

const double pi = 3.14159265358979323846;

// Sorted squared distances from point i to every other point j with pred(j) true (brute force).
template <class Pred>
std::vector<double> sorted_distances(const Eigen::MatrixXd& c, Eigen::Index i, Pred pred) {
  std::vector<double> d;
  for (Eigen::Index j = 0; j < c.rows(); ++j)
    if (j != i && pred(j)) d.push_back((c.row(j) - c.row(i)).squaredNorm());
  std::sort(d.begin(), d.end());
  return d;
}

// Neighbour rows [begin, begin + count) of point i are the `count` nearest points of `layer` (by distance).
void check_nearest(const gkc::PriorStructure<double>& s, const gkc::NeighbourMatrix& nb, Eigen::Index i, Eigen::Index begin,
                   Eigen::Index count, int layer) {
  const auto ref = sorted_distances(s.coordinates, i, [&](Eigen::Index j) { return s.layer(j) == layer; });
  std::vector<double> got;
  for (Eigen::Index a = begin; a < begin + count; ++a) {
    CHECK(s.layer(nb(a, i)) == layer);
    got.push_back((s.coordinates.row(nb(a, i)) - s.coordinates.row(i)).squaredNorm());
  }
  for (Eigen::Index a = 0; a < count; ++a)
    CHECK(got[static_cast<std::size_t>(a)] == Approx(ref[static_cast<std::size_t>(a)]).epsilon(1e-12));
}

}  // namespace

TEST_CASE("torus structure follows eq. 3.5 / 4.2 on the pose x gait x layer grid", "[manifold][structures]") {
  const gkc::StructureOptions opt = gkc::three_layer_torus_options(30, 20, {0.5, 1.0, 1.5}, 3.0);
  const auto s = gkc::make_structure<double>(opt);
  REQUIRE(s.size() == 1800);
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const double x = s.coordinates(i, 0), y = s.coordinates(i, 1), z = s.coordinates(i, 2);
    const double rho = std::hypot(x, y);
    const double r = opt.radii[static_cast<std::size_t>(s.layer(i))];
    CHECK(std::hypot(rho - 3.0, z) == Approx(r).epsilon(1e-12));  // on tube s at distance r from the core circle
    const double beta = std::atan2(y, x), alpha = std::atan2(z, rho - 3.0);
    const double beta_want = 2 * pi * s.gait(i) / 20.0, alpha_want = 2 * pi * s.pose(i) / 30.0;
    CHECK(std::abs(std::remainder(beta - beta_want, 2 * pi)) < 1e-12);
    CHECK(std::abs(std::remainder(alpha - alpha_want, 2 * pi)) < 1e-12);
    CHECK(s.index(s.pose(i), s.gait(i), s.layer(i)) == i);
  }
  CHECK(s.index(4, 2, 1) == (1 * 20 + 2) * 30 + 4);
}

TEST_CASE("cylinder structure follows eq. 4.3", "[manifold][structures]") {
  const auto s = gkc::make_structure<float>(gkc::three_layer_cylinder_options(30, 20));
  REQUIRE(s.size() == 1800);
  const std::vector<double> radii = {0.5, 1.0, 1.5};
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    CHECK(std::hypot(s.coordinates(i, 0), s.coordinates(i, 2)) == Approx(radii[static_cast<std::size_t>(s.layer(i))]).epsilon(1e-6));
    CHECK(s.coordinates(i, 1) == Approx(0.5 * s.gait(i)).margin(1e-6));
    CHECK(std::abs(std::remainder(std::atan2(s.coordinates(i, 2), s.coordinates(i, 0)) - 2 * pi * s.pose(i) / 30.0, 2 * pi)) < 1e-5);
  }
}

TEST_CASE("single-torus neighbours: the 10 nearest points (Fig. 3.4)", "[manifold][structures][neighbours]") {
  const auto s = gkc::make_structure<double>(gkc::torus_options(30, 20, 3.0, 1.0));
  const gkc::NeighbourMatrix nb = gkc::topology_neighbours(s);
  REQUIRE(nb.rows() == 10);  // the cross-layer count is ignored for one layer
  REQUIRE(nb.cols() == 600);
  for (Eigen::Index i = 0; i < s.size(); i += 7) check_nearest(s, nb, i, 0, 10, 0);
}

TEST_CASE("three-layer neighbours: m = 10 within-layer, n = 6 cross-layer split as in §4.4.1", "[manifold][structures][neighbours]") {
  for (const auto& opt : {gkc::three_layer_torus_options(), gkc::three_layer_cylinder_options()}) {
    const auto s = gkc::make_structure<double>(opt);
    const gkc::NeighbourMatrix nb = gkc::topology_neighbours(s);
    REQUIRE(nb.rows() == 16);
    for (Eigen::Index i = 0; i < s.size(); i += 5) {
      const int layer = s.layer(i);
      INFO("point " << i << " layer " << layer);
      std::set<Eigen::Index> distinct(nb.col(i).data(), nb.col(i).data() + 16);
      CHECK(distinct.size() == 16);
      check_nearest(s, nb, i, 0, 10, layer);
      if (layer == 1) {  // middle: 3 from the inner layer, 3 from the outer
        check_nearest(s, nb, i, 10, 3, 0);
        check_nearest(s, nb, i, 13, 3, 2);
      } else {  // inner or outer: all 6 from the middle layer
        check_nearest(s, nb, i, 10, 6, 1);
      }
    }
  }
  // Four layers: an interior layer splits n = 5 as 3 inner + 2 outer.
  gkc::StructureOptions four = gkc::three_layer_torus_options(12, 10, {0.4, 0.8, 1.2, 1.6}, 3.0);
  const auto s4 = gkc::make_structure<double>(four);
  gkc::TopologyNeighbourOptions nopt;
  nopt.within_layer = 8;
  nopt.cross_layer = 5;
  const gkc::NeighbourMatrix nb4 = gkc::topology_neighbours(s4, nopt);
  REQUIRE(nb4.rows() == 13);
  const Eigen::Index i = s4.index(3, 4, 2);
  check_nearest(s4, nb4, i, 8, 3, 1);
  check_nearest(s4, nb4, i, 11, 2, 3);
}

TEST_CASE("local-learning neighbourhoods: nearest 120 across layers (§4.3)", "[manifold][structures][neighbours]") {
  const auto s = gkc::make_structure<double>(gkc::three_layer_torus_options());
  const gkc::NeighbourMatrix patches = gkc::local_neighbourhoods(s);
  REQUIRE(patches.rows() == 120);
  REQUIRE(patches.cols() == 1800);
  for (Eigen::Index l = 0; l < s.size(); l += 37) {
    INFO("reference " << l);
    CHECK(patches(0, l) == l);
    const auto ref = sorted_distances(s.coordinates, l, [](Eigen::Index) { return true; });
    std::set<int> layers, poses, gaits;
    for (Eigen::Index a = 1; a < 120; ++a) {
      const Eigen::Index j = patches(a, l);
      CHECK((s.coordinates.row(j) - s.coordinates.row(l)).squaredNorm() == Approx(ref[static_cast<std::size_t>(a - 1)]).epsilon(1e-12));
      layers.insert(s.layer(j));
      poses.insert(s.pose(j));
      gaits.insert(s.gait(j));
    }
    if (s.layer(l) == 1) CHECK(layers.size() == 3);  // a middle-layer patch spans all layers (Fig. 4.5)
    CHECK(layers.size() >= 2);
    CHECK(poses.size() > 1);
    CHECK(gaits.size() > 1);
  }
  // The 10% cap.
  gkc::LocalNeighbourhoodOptions big;
  big.size = 500;
  CHECK(gkc::local_neighbourhoods(s, big).rows() == 180);
}

TEST_CASE("structure options and neighbour options are validated", "[manifold][structures][errors]") {
  gkc::StructureOptions o = gkc::three_layer_torus_options();
  o.radii = {1.0, 0.5};
  CHECK_THROWS_WITH(gkc::make_structure<double>(o), Catch::Contains("radii[1]"));
  o = gkc::torus_options(30, 20, 0.8, 1.0);
  CHECK_THROWS_WITH(gkc::make_structure<double>(o), Catch::Contains("major_radius"));
  o = gkc::torus_options(2, 20);
  CHECK_THROWS_WITH(gkc::make_structure<double>(o), Catch::Contains("poses = 2"));
  o = gkc::three_layer_cylinder_options(30, 20, {0.5, 1.0, 1.5}, 0.0);
  CHECK_THROWS_WITH(gkc::make_structure<double>(o), Catch::Contains("gait_spacing"));
  o.radii.clear();
  o.gait_spacing = 0.5;
  CHECK_THROWS_WITH(gkc::make_structure<double>(o), Catch::Contains("radii is empty"));

  const auto s = gkc::make_structure<double>(gkc::three_layer_torus_options(4, 3));
  gkc::TopologyNeighbourOptions n;
  n.within_layer = 6;
  n.cross_layer = 6;
  CHECK_THROWS_WITH(gkc::topology_neighbours(s, n), Catch::Contains("must exceed cross_layer"));
  n.within_layer = 12;
  n.cross_layer = 2;
  CHECK_THROWS_WITH(gkc::topology_neighbours(s, n), Catch::Contains("too few"));
  gkc::LocalNeighbourhoodOptions l;
  l.max_fraction = 0.01;  // ⌊0.01·36⌋ = 0
  CHECK_THROWS_WITH(gkc::local_neighbourhoods(s, l), Catch::Contains("no neighbour"));
  l.max_fraction = 1.5;
  CHECK_THROWS_WITH(gkc::local_neighbourhoods(s, l), Catch::Contains("max_fraction"));
}
