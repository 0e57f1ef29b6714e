// PLY read/write: bit-exact round trips, foreign files with extra properties, malformed input.
#include <catch2/catch.hpp>

#include <gkc/io/ply.hpp>
#include <limits>

#include "depth_io_test_files.hpp"

using gkc::PointFileEncoding;

TEMPLATE_TEST_CASE("PLY write -> read round trips bit-exactly", "[io][ply]", float, double) {
  using Scalar = TestType;
  gkc_test::ScratchDir dir("ply_rt");
  const auto p = gkc_test::random_points<Scalar>(500);
  for (auto enc : {PointFileEncoding::ascii, PointFileEncoding::binary}) {
    const std::string f = dir.file(enc == PointFileEncoding::ascii ? "a.ply" : "b.ply");
    gkc::write_ply(f, p, enc);
    const auto c = gkc::read_ply<Scalar>(f);
    CHECK(gkc_test::bit_equal(c.points, p));
    CHECK(c.skipped_invalid == 0);
    CHECK(c.width == 500);
    CHECK(c.height == 1);
    // Reading into the other precision converts the values.
    const auto d = gkc::read_ply<double>(f);
    CHECK(gkc_test::bit_equal(d.points, p.template cast<double>()));
  }
  // Empty clouds are valid files.
  gkc::write_ply(dir.file("e.ply"), gkc::Points3<Scalar>(3, 0));
  CHECK(gkc::read_ply<Scalar>(dir.file("e.ply")).empty());
}

TEST_CASE("PLY reader: extra properties and elements, other types, CRLF", "[io][ply]") {
  gkc_test::ScratchDir dir("ply_foreign");
  const std::string f = dir.file("mesh.ply");
  gkc_test::write_text(f,
                       "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info test\r\n"
                       "element vertex 3\r\nproperty uchar red\r\nproperty double z\r\nproperty float nx\r\n"
                       "property int x\r\nproperty short y\r\n"
                       "element face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n"
                       "255 0.5 1 -2 3\r\n0 -1.25e-3 0 7 -8\r\n12 3 0 0 0\r\n3 0 1 2\r\n");
  const auto c = gkc::read_ply<double>(f);
  REQUIRE(c.size() == 3);
  CHECK(c.points.col(0) == Eigen::Vector3d(-2, 3, 0.5));
  CHECK(c.points.col(1) == Eigen::Vector3d(7, -8, -1.25e-3));
  CHECK(c.points.col(2) == Eigen::Vector3d(0, 0, 3));

  // Binary with a face element before the vertices (list properties skipped by size).
  std::string b = "ply\nformat binary_little_endian 1.0\nelement face 2\nproperty list uchar int idx\n"
                  "element vertex 2\nproperty float x\nproperty uchar flag\nproperty float y\nproperty float z\n"
                  "end_header\n";
  auto put = [&](auto v) { b.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  put(std::uint8_t(3)), put(int(0)), put(int(1)), put(int(2));
  put(std::uint8_t(1)), put(int(5));
  put(1.5f), put(std::uint8_t(9)), put(2.5f), put(-3.5f);
  put(4.0f), put(std::uint8_t(0)), put(5.0f), put(6.0f);
  gkc_test::write_text(dir.file("b.ply"), b);
  const auto cb = gkc::read_ply<float>(dir.file("b.ply"));
  REQUIRE(cb.size() == 2);
  CHECK(cb.points.col(0) == Eigen::Vector3f(1.5f, 2.5f, -3.5f));
  CHECK(cb.points.col(1) == Eigen::Vector3f(4, 5, 6));
}

TEST_CASE("PLY reader: non-finite coordinates are dropped and counted, or kept", "[io][ply]") {
  gkc_test::ScratchDir dir("ply_nan");
  gkc::Points3<float> p(3, 4);
  p << 1, std::numeric_limits<float>::quiet_NaN(), 3, 4,  //
      5, 6, std::numeric_limits<float>::infinity(), 8,   //
      9, 10, 11, 12;
  for (auto enc : {PointFileEncoding::ascii, PointFileEncoding::binary}) {
    gkc::write_ply(dir.file("n.ply"), p, enc);
    const auto c = gkc::read_ply<float>(dir.file("n.ply"));
    CHECK(c.skipped_invalid == 2);
    REQUIRE(c.size() == 2);
    CHECK(c.points.col(0) == p.col(0));
    CHECK(c.points.col(1) == p.col(3));
    const auto k = gkc::read_ply<float>(dir.file("n.ply"), true);
    CHECK(k.size() == 4);
    CHECK(gkc_test::bit_equal(k.points, p));
  }
}

TEST_CASE("PLY reader: malformed files name the file and the problem", "[io][ply]") {
  gkc_test::ScratchDir dir("ply_bad");
  const std::string f = dir.file("bad.ply");
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n";
  auto fails = [&](const std::string& text, const std::string& what) {
    gkc_test::write_text(f, text);
    CHECK_THROWS_WITH(gkc::read_ply<float>(f), Catch::Contains(f) && Catch::Contains(what));
  };
  CHECK_THROWS_WITH(gkc::read_ply<float>(dir.file("missing.ply")), Catch::Contains("cannot open"));
  fails("", "not a PLY file");
  fails("PLY\n", "not a PLY file");
  fails(head, "no end_header");
  fails(head + "1 2 3\n", ":7: unknown header keyword '1'");
  fails(head + "end_header\n1 2 3\n", "has 1 of 2 lines");
  fails(head + "end_header\n1 2 3\n4 5 6\n7 8 9\n", "data after the last element");
  fails(head + "end_header\n1 2 3\n4 5\n", ":9: element 'vertex': too few values");
  fails(head + "end_header\n1 2 3\n4 5 6 7\n", ":9: element 'vertex': 4 values, expected 3");
  fails(head + "end_header\n1 2 3\n4 five 6\n", "cannot parse 'five'");
  fails("ply\nformat binary_big_endian 1.0\nelement vertex 0\nproperty float x\nend_header\n",
        "unsupported encoding binary_big_endian");
  fails("ply\nformat utf8 1.0\nend_header\n", "unknown format");
  fails("ply\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n", "no format line");
  fails("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n",
        "no property 'z'");
  fails("ply\nformat ascii 1.0\nelement face 0\nend_header\n", "no 'vertex' element");
  fails("ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "malformed element line");
  fails("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", "unknown property type");
  fails("ply\nformat ascii 1.0\nelement vertex 1\nproperty uchar x\nproperty float y\nproperty float z\nend_header\n"
        "300 1 1\n",
        "cannot parse '300'");
  fails("ply\nformat ascii 1.0\nbogus line\nend_header\n", "unknown header keyword 'bogus'");
  // Binary: truncated and trailing data.
  gkc::Points3<float> p = gkc_test::random_points<float>(10);
  gkc::write_ply(f, p, PointFileEncoding::binary);
  const std::string good = gkc_test::read_bytes(f);
  fails(good.substr(0, good.size() - 5), "truncated binary data");
  fails(good + "xyz", "3 bytes after the last element");
  CHECK_THROWS_AS(gkc::write_ply(f, p, PointFileEncoding::binary_compressed), std::invalid_argument);
  CHECK_THROWS_WITH(gkc::write_ply("/nonexistent_dir_gkc/x.ply", p), Catch::Contains("cannot open file for writing"));
}
