// Euler conventions, FK in float and double, gait vector, cycle detection, eq. 4.1 and the procedural walker.
#include <catch2/catch.hpp>
#include <gkc/io/mocap.hpp>
#include <gkc/mocap.hpp>

#include <filesystem>
#include <map>
#include <random>

#include "mocap/mocap_test_data.hpp"

TEST_CASE("euler_angles inverts euler_rotation for all orders, both compositions, near gimbal lock", "[mocap][euler]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-179, 179), mid(-89, 89);
  const std::array<std::array<int, 3>, 6> orders = {{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (auto comp : {gkc::EulerComposition::first_outermost, gkc::EulerComposition::first_innermost})
    for (const auto& o : orders)
      for (int k = 0; k < 50; ++k) {
        Eigen::Vector3d a(u(rng), mid(rng), u(rng));
        if (k == 0) a[1] = 90;  // gimbal lock
        const Eigen::Matrix3d R = gkc::euler_rotation<double>(o, a, comp);
        const Eigen::Vector3d b = gkc::euler_angles(R, o, comp, a);
        CHECK((gkc::euler_rotation<double>(o, b, comp) - R).norm() < 1e-9);
        if (k > 0) CHECK((b - a).norm() < 1e-7);  // the hint selects the original branch
      }
}

TEMPLATE_TEST_CASE("FK in float agrees with double on the walker (float rounding over ~10 chained joints)", "[mocap][fk]", float, double) {
  const gkc::WalkerSubject w = gkc::make_walker(3, {1});
  const Eigen::MatrixXd pd = gkc::joint_positions(w.skeleton, w.motion.channels);
  const auto pf = gkc::joint_positions(w.skeleton, Eigen::Matrix<TestType, Eigen::Dynamic, Eigen::Dynamic>(w.motion.channels.cast<TestType>()));
  // ~1e-7 relative per operation × a few dozen operations × 2000 mm ≈ 0.05 mm for float.
  const double tol = std::is_same<TestType, float>::value ? 0.05 : 1e-9;
  CHECK((pf.template cast<double>() - pd).cwiseAbs().maxCoeff() < tol);
}

TEST_CASE("FK: yawing the root rotates every joint about the root (invariance)", "[mocap][fk]") {
  const gkc::WalkerSubject w = gkc::make_walker(2, {1});
  Eigen::MatrixXd g = w.gait.col(10);
  const Eigen::Matrix<double, 46, 1> g0 = g;
  Eigen::Matrix<double, 46, 1> g1 = g0;
  // Root M = Rz·Ry·Rx with rx = rz = 0 for this check, then ry += 30 is a pure yaw.
  g1[3] = g1[5] = 0;
  Eigen::Matrix<double, 46, 1> g2 = g1;
  g2[4] += 30;
  const auto p1 = gkc::joint_positions(w.skeleton, gkc::motion_from_gait(w.skeleton, g1).channels);
  const auto p2 = gkc::joint_positions(w.skeleton, gkc::motion_from_gait(w.skeleton, g2).channels);
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(30 * EIGEN_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d root = p1.col(0).head(3);
  for (int j = 0; j < w.skeleton.size(); ++j)
    CHECK((Ry * (p1.col(0).segment<3>(3 * j) - root) + root - p2.col(0).segment<3>(3 * j)).norm() < 1e-9);
}

TEST_CASE("gait vector: 46 entries, round trip through a motion, and bad skeletons", "[mocap][gait]") {
  CHECK(gkc::gait_layout().size() == 46);
  int angles = 0;
  for (const char* j : gkc::gait_joints())
    for (const auto& e : gkc::gait_layout()) angles += std::string(e.bone) == j;
  CHECK(angles == 40);
  const gkc::MocapSkeleton s = gkc::cmu_template_skeleton();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-40, 40);
  Eigen::MatrixXd g(46, 5);
  for (Eigen::Index i = 0; i < g.size(); ++i) g(i) = u(rng);
  const gkc::MocapMotion m = gkc::motion_from_gait(s, g);
  CHECK((gkc::gait_from_motion(s, m) - g).cwiseAbs().maxCoeff() < 1e-12);
  gkc::MocapSkeleton bad = s;
  bad.names[bad.find("ltibia")] = "lshin";
  CHECK_THROWS_WITH(gkc::gait_from_motion(bad, m), Catch::Contains("no bone 'ltibia'"));
  CHECK_THROWS_AS(gkc::motion_from_gait(s, Eigen::MatrixXd(45, 2)), std::invalid_argument);
}

namespace {
struct Trial {
  std::string asf, motion;
  int heel_cycles;  // stated count, heel strike to heel strike, both sides (CycleStart::both)
  int all_cycles;   // stated count with CycleEvents::all (heel strikes and mid-swings), both sides
};

/// Independent evidence that frames [a, b] hold a stride of the foot whose ankle positions (mm,
/// y up) are rows 3j..3j+2 of p: the ankle moves forward by more than `travel` mm between the ends
/// (one stride; standing or stepping in place fails) and lifts by more than `lift` mm in between.
bool foot_strides(const Eigen::MatrixXd& p, int j, double a, double b, double travel, double lift) {
  const Eigen::Index i0 = static_cast<Eigen::Index>(std::lround(a)), i1 = static_cast<Eigen::Index>(std::lround(b));
  const Eigen::Vector3d d = p.block<3, 1>(3 * j, i1) - p.block<3, 1>(3 * j, i0);
  const Eigen::VectorXd y = p.row(3 * j + 1).segment(i0, i1 - i0 + 1).transpose();
  return std::hypot(d[0], d[2]) > travel && y.maxCoeff() - y.minCoeff() > lift;
}
}  // namespace

TEST_CASE("cycle detection finds the stated cycles in every staged walking trial; resampled cycles close", "[mocap][cycles][data]") {
  MOCAP_DATA(root, "cmu");
  const std::string d = gkc::testing::data_dir().string() + "/";
  // Per-trial counts, both sides. Heel strike to heel strike (the default events) finds none in four
  // cgspeed clips of ~2 s (~1.5 cycles each): 69_03 stands until frame ~85 and ends before the next
  // left heel strike (hip-difference extrema: min 155, max 240, clip ends at 272); 86_09 (walking
  // only for its first 2 s: max before frame 1, min 95, max 190, ends at 251), 91_31 (slow start:
  // standing to frame ~15, max 95, min 170, ends at 247) and 111_34 (slow: max before frame 1,
  // min 75, max 160, ends at 247). Each still holds one complete stride between two mid-swings (legs
  // passing, zeros of the hip-flexion difference): 69_03 frames 85–266 (left), 86_09 16–219 (left),
  // 91_31 15–207 (right), 111_34 15–194 (left); both ankles move forward by a stride and lift inside
  // each of them (checked below for every cycle). 69_03's and 91_31's strides begin with the first
  // step from standing.
  const std::vector<Trial> trials = {
      {"cmu/07/07-walk.asf", "cmu/07/07_01.amc", 2, 5}, {"cmu/07/07-walk.asf", "cmu/07/07_02.amc", 3, 6},
      {"cmu/07/07-walk.asf", "cmu/07/07_09.amc", 3, 6}, {"cmu/07/07-walk.asf", "cmu/07/07_10.amc", 3, 6},
      {"cmu/07/07-walk.asf", "cmu/07/07_11.amc", 3, 5}, {"cmu/16/16.asf", "cmu/16/16_15.amc", 4, 9},
      {"cmu/35/35.asf", "cmu/35/35_01.amc", 3, 6},      {"", "cmu_bvh/02/02_02.bvh", 3, 5},
      {"", "cmu_bvh/08/08_02.bvh", 2, 4},               {"", "cmu_bvh/08/08_05.bvh", 2, 3},
      {"", "cmu_bvh/10/10_04.bvh", 1, 3},               {"", "cmu_bvh/12/12_01.bvh", 1, 2},
      {"", "cmu_bvh/26/26_01.bvh", 1, 1},               {"", "cmu_bvh/32/32_01.bvh", 1, 3},
      {"", "cmu_bvh/39/39_01.bvh", 2, 4},               {"", "cmu_bvh/43/43_01.bvh", 1, 3},
      {"", "cmu_bvh/45/45_01.bvh", 1, 2},               {"", "cmu_bvh/46/46_01.bvh", 1, 2},
      {"", "cmu_bvh/49/49_01.bvh", 1, 2},               {"", "cmu_bvh/56/56_01.bvh", 1, 3},
      {"", "cmu_bvh/69/69_03.bvh", 0, 1},               {"", "cmu_bvh/86/86_09.bvh", 0, 1},
      {"", "cmu_bvh/91/91_31.bvh", 0, 1},               {"", "cmu_bvh/104/104_02.bvh", 1, 2},
      {"", "cmu_bvh/111/111_34.bvh", 0, 1},             {"", "cmu_bvh/132/132_18.bvh", 1, 1},
      {"", "cmu_bvh/143/143_32.bvh", 4, 9},
  };
  gkc::CycleDetectionOptions heel;
  heel.start = gkc::CycleStart::both;
  gkc::CycleDetectionOptions all = heel;
  all.events = gkc::CycleEvents::all;
  int heel_total = 0, all_total = 0;
  for (const Trial& t : trials) {
    INFO(t.motion);
    Eigen::MatrixXd g, p;
    double dt;
    int la, ra;
    if (t.asf.empty()) {
      const auto b = gkc::read_bvh(d + t.motion, {gkc::cmu_length_unit_mm});
      const int f = b.motion.frames() - 1;  // frame 1 is the converter's T-pose
      g = gkc::gait_from_bvh(b.skeleton, b.motion).rightCols(f);
      p = gkc::joint_positions(b.skeleton, b.motion).rightCols(f);
      dt = b.motion.frame_time;
      la = b.skeleton.find("LeftFoot");
      ra = b.skeleton.find("RightFoot");
    } else {
      const auto s = gkc::read_asf(d + t.asf);
      const auto m = gkc::read_amc(d + t.motion, s);
      g = gkc::gait_from_motion(s, m);
      p = gkc::joint_positions(s, m);
      dt = m.frame_time;
      la = s.find("lfoot");
      ra = s.find("rfoot");
    }
    REQUIRE(la > 0);
    REQUIRE(ra > 0);
    const auto heel_cycles = gkc::detect_gait_cycles(g, dt, heel);
    CHECK(static_cast<int>(heel_cycles.size()) == t.heel_cycles);
    const auto cycles = gkc::detect_gait_cycles(g, dt, all);
    CHECK(static_cast<int>(cycles.size()) == t.all_cycles);
    CHECK(cycles.size() >= 1);  // every staged walking trial holds a complete cycle
    int heel_in_all = 0;
    for (const auto& c : cycles) heel_in_all += c.event == gkc::GaitEvent::heel_strike;
    CHECK(heel_in_all == t.heel_cycles);  // `all` adds mid-swing cycles to the same heel-strike ones
    heel_total += static_cast<int>(heel_cycles.size());
    all_total += static_cast<int>(cycles.size());
    for (const auto& c : cycles) {
      INFO("cycle " << c.start << "-" << c.end);
      CHECK(c.frames() * dt > 0.5);
      CHECK(c.frames() * dt < 2.0);
      // Both feet step (a stride of > 0.5 m, a lift of > 50 mm) and so does the root.
      CHECK(foot_strides(p, la, c.start, c.end, 500, 50));
      CHECK(foot_strides(p, ra, c.start, c.end, 500, 50));
      CHECK(foot_strides(p, 0, c.start, c.end, 500, 0));
      const Eigen::MatrixXd r = gkc::resample_cycle(g, c, {30, true});
      // Closure: first and last pose (one cycle apart, same gait phase) within 15° RMS over the
      // 40 joint angles; per-stride variability and the standing/turning starts make up the rest
      // (largest: 132_18, 12°; 91_31's stride from standing, 11°).
      const double rms = std::sqrt((r.col(0) - r.col(29)).tail(40).squaredNorm() / 40);
      CHECK(rms < 15.0);
      const Eigen::MatrixXd q = gkc::resample_cycle(g, c);
      CHECK(q.cols() == 30);
      // Periodic sampling: the wrap step (last → first) is no bigger than a few ordinary steps.
      const double wrap = (q.col(0) - q.col(29)).tail(40).cwiseAbs().maxCoeff();
      double step = 0;
      for (int i = 0; i + 1 < 30; ++i) step = std::max(step, (q.col(i + 1) - q.col(i)).tail(40).cwiseAbs().maxCoeff());
      CHECK(wrap < 3 * step + 10);
    }
  }
  CHECK(heel_total == 45);
  CHECK(all_total == 96);
  // Subject 35's 23 walking CSVs (30 fps): at least two heel-strike cycles each, 84 in all.
  const auto s35 = gkc::read_asf(d + "cmu/35/35.asf");
  int csv_total = 0, csv_files = 0;
  for (const auto& e : std::filesystem::directory_iterator(d + "cmu/35/csv_30fps_from_cmu35WalkJog")) {
    if (e.path().extension() != ".csv") continue;
    INFO(e.path());
    const auto m = gkc::read_channel_csv(e.path().string(), s35);
    const auto g = gkc::gait_from_motion(s35, m);
    const auto cycles = gkc::detect_gait_cycles(g, m.frame_time, heel);
    CHECK(cycles.size() >= 2);
    for (const auto& c : cycles) {
      const Eigen::MatrixXd r = gkc::resample_cycle(g, c, {30, true});
      CHECK(std::sqrt((r.col(0) - r.col(29)).tail(40).squaredNorm() / 40) < 15.0);
    }
    csv_total += static_cast<int>(cycles.size());
    ++csv_files;
  }
  CHECK(csv_files == 23);
  CHECK(csv_total == 84);
}

TEST_CASE("mid-swing events: zeros of the hip-flexion difference, located to sub-frame precision", "[mocap][cycles]") {
  // d(t) = lfemur.rx − rfemur.rx = A·cos(2πt/T): right heel strikes (maxima) at t = kT, left heel
  // strikes at (k + ½)T, left mid-swings (falling zeros) at (k + ¼)T, right ones at (k + ¾)T.
  const double dt = 1.0 / 120, T = 1.1, A = 40, phase = 0.3;  // frames: T/dt = 132
  const int n = 400;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(46, n);
  for (int f = 0; f < n; ++f) {
    const double x = A * std::cos(2 * EIGEN_PI * (f * dt / T - phase));
    g(gkc::gait_index::lfemur_rx, f) = 0.5 * x - 10;
    g(gkc::gait_index::rfemur_rx, f) = -0.5 * x - 10;
  }
  gkc::CycleDetectionOptions o;
  o.start = gkc::CycleStart::both;
  o.events = gkc::CycleEvents::mid_swings;
  o.smoothing_s = 0;  // the moving average would flatten extrema of a pure cosine only slightly, but exactly 0 is cleaner
  const auto c = gkc::detect_gait_cycles(g, dt, o);
  const double period = T / dt;
  REQUIRE(c.size() >= 3);
  for (const auto& x : c) {
    CHECK(x.event == gkc::GaitEvent::mid_swing);
    CHECK(x.frames() == Approx(period).margin(0.05));
    // Left mid-swing: falling zero, phase ¼ after a maximum; right: phase ¾.
    const double u = x.start / period - phase, want = x.side == gkc::CycleStart::left ? 0.25 : 0.75;
    CHECK(std::abs(u - std::floor(u) - want) * period < 0.05);  // within 0.05 frames (linear interpolation of a sine zero)
  }
  // Heel strikes and mid-swings interleave a quarter cycle apart with CycleEvents::all.
  o.events = gkc::CycleEvents::all;
  const auto both = gkc::detect_gait_cycles(g, dt, o);
  for (std::size_t k = 0; k + 1 < both.size(); ++k) CHECK(both[k + 1].start - both[k].start == Approx(period / 4).margin(0.1));
  // A hip difference that never crosses zero (one hip always more flexed) has heel strikes but no mid-swings.
  g.row(gkc::gait_index::lfemur_rx).array() += 50;
  o.events = gkc::CycleEvents::mid_swings;
  CHECK(gkc::detect_gait_cycles(g, dt, o).empty());
  o.events = gkc::CycleEvents::heel_strikes;
  CHECK(!gkc::detect_gait_cycles(g, dt, o).empty());
}

TEST_CASE("resampling is angle-aware: a joint crossing ±180° interpolates through 180°", "[mocap][cycles]") {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(46, 3);
  g(4, 0) = 170;
  g(4, 1) = -170;  // +20° step through 180°
  g(4, 2) = -150;
  const Eigen::MatrixXd r = gkc::resample_cycle(g, {0.0, 2.0}, {5, true});
  const Eigen::VectorXd expect = (Eigen::VectorXd(5) << 170, 180, 190, 200, 210).finished();
  // Unwrapped, then shifted so the row mean (190) maps into (−180, 180]: −170 … 150 is 190 − 360.
  CHECK((r.row(4).transpose() - (expect.array() - 360).matrix()).cwiseAbs().maxCoeff() < 1e-12);
  CHECK_THROWS_AS(gkc::resample_cycle(g, {0.0, 5.0}), std::invalid_argument);
  CHECK_THROWS_AS(gkc::resample_cycle(g, {0.0, 2.0}, {1}), std::invalid_argument);
}

TEMPLATE_TEST_CASE("diversification (eq. 4.1) preserves the cycle mean and scales deviations exactly", "[mocap][diversify]", float, double) {
  using M = Eigen::Matrix<TestType, Eigen::Dynamic, Eigen::Dynamic>;
  const gkc::WalkerSubject w = gkc::make_walker(5, {3});
  const auto cycles = gkc::detect_gait_cycles(w.gait, w.motion.frame_time);
  REQUIRE(!cycles.empty());
  const M y = gkc::resample_cycle(w.gait, cycles[0]).cast<TestType>();
  const TestType eps = std::is_same<TestType, float>::value ? TestType(1e-3) : TestType(1e-10);  // degrees/mm of ~1e3 magnitude
  for (TestType s : {TestType(0.4), TestType(1.25), TestType(0.667)}) {
    const M z = gkc::diversify_gait(y, s);
    const auto my = y.rowwise().mean().eval(), mz = z.rowwise().mean().eval();
    CHECK((my - mz).cwiseAbs().maxCoeff() < eps);
    const M dy = y.colwise() - my, dz = z.colwise() - mz;
    CHECK((dz.bottomRows(43) - s * dy.bottomRows(43)).cwiseAbs().maxCoeff() < eps);
    CHECK(z.topRows(3) == y.topRows(3));  // root translation untouched by default
    CHECK((gkc::diversify_gait(y, s, true).topRows(3).colwise() - my.head(3) - s * dy.topRows(3)).cwiseAbs().maxCoeff() < eps * 10);
  }
  CHECK_THROWS_AS(gkc::diversify_gait(y, TestType(0)), std::invalid_argument);
  const auto all = gkc::diversify_gaits({y.template cast<double>()});
  CHECK(all.size() == 2);
  gkc::DiversifyOptions bad;
  bad.scales = {};
  CHECK_THROWS_AS(gkc::diversify_gaits({}, bad), std::invalid_argument);
}

TEST_CASE("procedural walker: 20 distinct subjects that walk like humans", "[mocap][walker]") {
  std::vector<double> heights;
  for (int i = 0; i < 20; ++i) {
    INFO("subject " << i);
    const gkc::WalkerSubject w = gkc::make_walker(i);
    heights.push_back(w.parameters.height_m);
    const gkc::MocapSkeleton& s = w.skeleton;
    const Eigen::MatrixXd p = gkc::joint_positions(s, w.motion);
    CHECK((gkc::gait_from_motion(s, w.motion) - w.gait).cwiseAbs().maxCoeff() < 1e-9);  // same representation
    const int la = s.find("lfoot"), ra = s.find("rfoot"), lt = s.find("ltoes"), rt = s.find("rtoes");
    // No ground penetration beyond 1 mm: ankles and toe bases stay at y >= −1 mm.
    double low = 1e9;
    for (int j : {la, ra, lt, rt}) low = std::min(low, p.row(3 * j + 1).minCoeff());
    CHECK(low > -1.0);
    CHECK(low < 60.0);  // and something is near the ground
    // Feet alternate: the left-minus-right ankle forward distance changes sign twice per cycle.
    const Eigen::VectorXd dz = p.row(3 * la + 2) - p.row(3 * ra + 2);
    int changes = 0;
    for (Eigen::Index f = 1; f < dz.size(); ++f) changes += (dz[f] > 0) != (dz[f - 1] > 0);
    const int per_cycle = static_cast<int>(std::lround(w.period_s * 120));
    CHECK(changes >= 2 * 3 - 1);
    CHECK(changes <= 2 * 3 + 1);
    // Step length (ankle separation at heel strike, the quantity the 0.5–0.9 m is about) and
    // stride length (travel per cycle, two steps).
    const double step = std::abs(dz[per_cycle]);
    CHECK(step > 500);
    CHECK(step < 900);
    const double stride = p(2, 2 * per_cycle) - p(2, per_cycle);
    CHECK(stride > 1000);
    CHECK(stride < 1800);
    // Cycle detection sees it walk.
    CHECK(!gkc::detect_gait_cycles(w.gait, w.motion.frame_time).empty());
  }
  std::sort(heights.begin(), heights.end());
  CHECK(std::adjacent_find(heights.begin(), heights.end()) == heights.end());  // distinct subjects
  CHECK_THROWS_AS(gkc::make_walker(-1), std::invalid_argument);
  gkc::WalkerOptions bad;
  bad.cycles = 0;
  CHECK_THROWS_AS(gkc::make_walker(0, bad), std::invalid_argument);
}

TEST_CASE("stick-figure strip: front and side rows, figures drawn, PNG written", "[mocap][png]") {
  const gkc::WalkerSubject w = gkc::make_walker(0, {1});
  const gkc::RgbImage img = gkc::render_stick_strip(w.skeleton, w.motion.channels, {0, 20, 40});
  CHECK(img.width == 3 * 160);
  CHECK(img.height == 2 * 240);
  // Each of the six panels has drawn (non-white) pixels.
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 3; ++col) {
      int ink = 0;
      for (int y = row * 240; y < (row + 1) * 240; ++y)
        for (int x = col * 160; x < (col + 1) * 160; ++x) ink += img.pixels[(y * img.width + x) * 3] < 200;
      CHECK(ink > 100);
    }
  CHECK_THROWS_AS(gkc::render_stick_strip(w.skeleton, w.motion.channels, {1000}), std::invalid_argument);
  if (gkc::have_png()) {
    const auto path = std::filesystem::temp_directory_path() / "gkc_test_stick.png";
    gkc::write_rgb_png(path.string(), img);
    std::ifstream in(path, std::ios::binary);
    char sig[8];
    in.read(sig, 8);
    CHECK(std::string(sig + 1, 3) == "PNG");
    std::filesystem::remove(path);
  }
}
