// PCD read/write: bit-exact round trips in all three encodings, PCL-style files, malformed input.
#include <catch2/catch.hpp>

#include <gkc/io/pcd.hpp>
#include <limits>

#include "depth_io_test_files.hpp"

using gkc::PointFileEncoding;

namespace {
std::vector<PointFileEncoding> all_encodings() {
#ifdef GKC_HAVE_LZF
  return {PointFileEncoding::ascii, PointFileEncoding::binary, PointFileEncoding::binary_compressed};
#else
  return {PointFileEncoding::ascii, PointFileEncoding::binary};
#endif
}
}  // namespace

TEMPLATE_TEST_CASE("PCD write -> read round trips bit-exactly, organisation kept", "[io][pcd]", float, double) {
  using Scalar = TestType;
  gkc_test::ScratchDir dir("pcd_rt");
  gkc::PointCloud<Scalar> cloud;
  cloud.points = gkc_test::random_points<Scalar>(24 * 17);
  cloud.points(1, 5) = std::numeric_limits<Scalar>::quiet_NaN();  // an organised cloud's "no depth"
  cloud.width = 24;
  cloud.height = 17;
  for (auto enc : all_encodings()) {
    const std::string f = dir.file("c" + std::to_string(int(enc)) + ".pcd");
    gkc::write_pcd(f, cloud, enc);
    const auto kept = gkc::read_pcd<Scalar>(f, true);
    CHECK(kept.width == 24);
    CHECK(kept.height == 17);
    CHECK(gkc_test::bit_equal(kept.points, cloud.points));
    const auto dropped = gkc::read_pcd<Scalar>(f);
    CHECK(dropped.skipped_invalid == 1);
    CHECK(dropped.height == 1);
    CHECK(dropped.size() == 24 * 17 - 1);
    CHECK(gkc_test::bit_equal(dropped.points, gkc::finite_points(cloud.points)));
  }
  gkc::write_pcd(dir.file("e.pcd"), gkc::Points3<Scalar>(3, 0), PointFileEncoding::ascii);
  CHECK(gkc::read_pcd<Scalar>(dir.file("e.pcd")).empty());
}

TEST_CASE("PCD reader: PCL-style header with extra fields, counts and types", "[io][pcd]") {
  gkc_test::ScratchDir dir("pcd_foreign");
  const std::string f = dir.file("pcl.pcd");
  gkc_test::write_text(f,
                       "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS rgb x y z normal\n"
                       "SIZE 4 4 8 2 4\nTYPE U F F I F\nCOUNT 1 1 1 1 3\nWIDTH 2\nHEIGHT 1\n"
                       "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                       "4278190080 0.25 -1.5 7 0 0 1\n0 nan 2 -3 1 0 0\n");
  const auto c = gkc::read_pcd<double>(f, true);
  REQUIRE(c.size() == 2);
  CHECK(c.points.col(0) == Eigen::Vector3d(0.25, -1.5, 7));
  CHECK(std::isnan(c.points(0, 1)));
  CHECK(c.points(2, 1) == -3);
  const auto d = gkc::read_pcd<double>(f);
  CHECK(d.size() == 1);
  CHECK(d.skipped_invalid == 1);

  // Binary with interleaved extra fields.
  std::string b = "VERSION .7\nFIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                  "POINTS 2\nDATA binary\n";
  auto put = [&](auto v) { b.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  put(1.f), put(2.f), put(3.f), put(0xffu), put(4.f), put(5.f), put(6.f), put(0u);
  gkc_test::write_text(dir.file("b.pcd"), b);
  const auto cb = gkc::read_pcd<float>(dir.file("b.pcd"));
  REQUIRE(cb.size() == 2);
  CHECK(cb.points.col(1) == Eigen::Vector3f(4, 5, 6));
}

TEST_CASE("PCD reader: malformed files name the file and the problem", "[io][pcd]") {
  gkc_test::ScratchDir dir("pcd_bad");
  const std::string f = dir.file("bad.pcd");
  auto fails = [&](const std::string& text, const std::string& what) {
    gkc_test::write_text(f, text);
    CHECK_THROWS_WITH(gkc::read_pcd<float>(f), Catch::Contains(f) && Catch::Contains(what));
  };
  const std::string fields = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  CHECK_THROWS_WITH(gkc::read_pcd<float>(dir.file("missing.pcd")), Catch::Contains("cannot open"));
  fails("", "no DATA line");
  fails(fields + "WIDTH 2\nHEIGHT 1\nPOINTS 2\n", "no DATA line");
  fails(fields + "WIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n", "POINTS 3 != WIDTH 2 x HEIGHT 1");
  fails("FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n", ":2: SIZE has 2 entries for 3 FIELDS");
  fails("FIELDS x y z\nSIZE 4 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2 3\n", ":3: TYPE has 2 entries");
  fails("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1\nWIDTH 1\nDATA ascii\n1 2 3\n", ":4: COUNT has 2 entries");
  fails("FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n", "field 'z': invalid SIZE '3'");
  fails("FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nWIDTH 1\nDATA ascii\n1 2 3\n", "field 'z': invalid TYPE 'Q'");
  fails("FIELDS x y z\nSIZE 4 4 8\nTYPE F F U\nWIDTH 1\nDATA ascii\n1 2 3\n", "unsupported TYPE/SIZE U8");
  fails("FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2\n", "no field 'z'");
  fails(fields + "WIDTH 1\nDATA zip\n", "unsupported DATA encoding 'zip'");
  fails(fields + "WIDTH 1\nHEIGHT -1\nDATA ascii\n", "HEIGHT: expected one non-negative integer");
  fails(fields + "DATA ascii\n1 2 3\n", "no WIDTH");
  fails(fields + "WIDTH 2\nDATA ascii\n1 2 3\n", "unexpected end of file: 1 of 2 points");
  fails(fields + "WIDTH 1\nDATA ascii\n1 2 3\n4 5 6\n", "more data lines than POINTS 1");
  fails(fields + "WIDTH 2\nDATA ascii\n1 2 3\n4 5\n", ":8: 2 values, expected 3");
  fails(fields + "WIDTH 1\nDATA ascii\n1 2 x3\n", ":7: field 'z': cannot parse 'x3'");
  fails(fields + "WIDTH 1\nBOGUS 1\nDATA ascii\n1 2 3\n", "unknown header keyword 'BOGUS'");

  gkc::Points3<float> p = gkc_test::random_points<float>(100);
  gkc::write_pcd(f, p, PointFileEncoding::binary);
  const std::string bin = gkc_test::read_bytes(f);
  fails(bin.substr(0, bin.size() - 1), "truncated binary data: 100 points need 1200 bytes, 1199 left");
  fails(bin + "!", "1 bytes after the last point");
#ifdef GKC_HAVE_LZF
  gkc::write_pcd(f, p, PointFileEncoding::binary_compressed);
  const std::string lzf = gkc_test::read_bytes(f);
  const std::size_t body = lzf.find("DATA binary_compressed\n") + 23;
  fails(lzf.substr(0, body + 4), "missing the two size words");
  fails(lzf.substr(0, lzf.size() - 10), "binary_compressed: truncated");
  std::string wrong_size = lzf;
  wrong_size[body + 4] = char(wrong_size[body + 4] + 4);  // uncompressed size + 4
  fails(wrong_size, "uncompressed size 1204 != 100 points x 12 bytes");
  std::string corrupt = lzf;
  for (std::size_t i = body + 8; i < corrupt.size(); i += 3) corrupt[i] = char(0xff);
  fails(corrupt, "LZF data is corrupt");
#else
  fails(fields + "WIDTH 1\nDATA binary_compressed\n", "needs LZF support");
#endif
  gkc::PointCloud<float> bad;
  bad.points = p;
  bad.width = 7;
  bad.height = 3;
  CHECK_THROWS_AS(gkc::write_pcd(f, bad), std::invalid_argument);
}
