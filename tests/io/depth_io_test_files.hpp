// Test-only helpers for the depth/point-cloud I/O tests: scratch files and random clouds.
#pragma once

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <gkc/pointcloud/point_cloud.hpp>
#include <random>
#include <string>
#include <unistd.h>

namespace gkc_test {

/// A fresh scratch folder per test case, removed at scope exit.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name) {
    path = std::filesystem::temp_directory_path() / ("gkc_depth_io_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}
inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// n random points with awkward values (tiny, huge, negative, subnormal-free), fixed seed.
template <class Scalar>
gkc::Points3<Scalar> random_points(int n, unsigned seed = 5) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> e(-12, 6);
  gkc::Points3<Scalar> p(3, n);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) p(a, i) = Scalar(u(rng) * std::pow(10.0, e(rng)));
  return p;
}

template <class Derived1, class Derived2>
bool bit_equal(const Eigen::DenseBase<Derived1>& a, const Eigen::DenseBase<Derived2>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const auto x = a.derived()(i, j);
      const auto y = b.derived()(i, j);
      if (std::memcmp(&x, &y, sizeof(x)) != 0) return false;
    }
  return true;
}

}  // namespace gkc_test
