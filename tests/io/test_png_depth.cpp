// 16-bit PNG depth images through libpng: round trip, wrong pixel formats, damaged files.
#include <catch2/catch.hpp>

#include <gkc/io/png_depth.hpp>
#include <limits>
#include <random>

#include "depth_io_test_files.hpp"

#ifdef GKC_HAVE_PNG
namespace {
// An 8-bit gray or 16-bit RGB PNG written directly with libpng (what the reader must reject).
void write_other_png(const std::string& path, int bit_depth, int color_type, int channels) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  REQUIRE(f);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, 4, 3, bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<unsigned char> row(std::size_t(4 * channels * bit_depth / 8), 7);
  for (int v = 0; v < 3; ++v) png_write_row(png, row.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}
}  // namespace

TEST_CASE("PNG depth write -> read round trips every 16-bit value", "[io][png]") {
  gkc_test::ScratchDir dir("png_rt");
  gkc::DepthImage<std::uint16_t> img(37, 53);
  std::mt19937 rng(3);
  for (Eigen::Index i = 0; i < img.size(); ++i) img.data()[i] = std::uint16_t(rng() & 0xffffu);
  img(0, 0) = 0;
  img(0, 1) = 65535;
  img(1, 0) = 1;
  img(1, 1) = 256;  // byte order matters
  gkc::write_png_depth(dir.file("d.png"), img);
  const auto back = gkc::read_png_depth(dir.file("d.png"));
  REQUIRE(back.rows() == 37);
  REQUIRE(back.cols() == 53);
  CHECK((back == img).all());
}

TEST_CASE("PNG depth: wrong formats and damaged files name the file and the problem", "[io][png]") {
  gkc_test::ScratchDir dir("png_bad");
  CHECK_THROWS_WITH(gkc::read_png_depth(dir.file("missing.png")), Catch::Contains("cannot open"));
  gkc_test::write_text(dir.file("text.png"), "this is not a png file");
  CHECK_THROWS_WITH(gkc::read_png_depth(dir.file("text.png")), Catch::Contains("text.png") && Catch::Contains("not a PNG"));
  gkc_test::write_text(dir.file("short.png"), "\x89PN");
  CHECK_THROWS_WITH(gkc::read_png_depth(dir.file("short.png")), Catch::Contains("not a PNG"));
  write_other_png(dir.file("gray8.png"), 8, PNG_COLOR_TYPE_GRAY, 1);
  CHECK_THROWS_WITH(gkc::read_png_depth(dir.file("gray8.png")),
                    Catch::Contains("gray8.png") && Catch::Contains("not a 16-bit grayscale depth image (bit depth 8"));
  write_other_png(dir.file("rgb16.png"), 16, PNG_COLOR_TYPE_RGB, 3);
  CHECK_THROWS_WITH(gkc::read_png_depth(dir.file("rgb16.png")), Catch::Contains("colour type 2"));

  gkc::DepthImage<std::uint16_t> img = gkc::DepthImage<std::uint16_t>::Constant(64, 64, 1234);
  for (Eigen::Index i = 0; i < img.size(); ++i) img.data()[i] = std::uint16_t(i * 7919);
  gkc::write_png_depth(dir.file("good.png"), img);
  const std::string good = gkc_test::read_bytes(dir.file("good.png"));
  gkc_test::write_text(dir.file("trunc.png"), good.substr(0, good.size() / 2));
  CHECK_THROWS_WITH(gkc::read_png_depth(dir.file("trunc.png")),
                    Catch::Contains("trunc.png") && Catch::Contains("corrupt or truncated PNG"));
  std::string flipped = good;
  flipped[flipped.size() / 2] = char(~flipped[flipped.size() / 2]);  // breaks the IDAT CRC / zlib stream
  gkc_test::write_text(dir.file("flip.png"), flipped);
  CHECK_THROWS_WITH(gkc::read_png_depth(dir.file("flip.png")), Catch::Contains("corrupt or truncated PNG"));

  CHECK_THROWS_AS(gkc::write_png_depth(dir.file("e.png"), gkc::DepthImage<std::uint16_t>(0, 5)), std::invalid_argument);
  CHECK_THROWS_WITH(gkc::write_png_depth("/nonexistent_dir_gkc/d.png", img), Catch::Contains("cannot open file for writing"));
}
#endif

TEST_CASE("to_depth_units rounds metres to sensor units and marks no-reading pixels 0", "[io][png]") {
  gkc::DepthImage<float> m(1, 6);
  m << 1.2344f, 0.f, -1.f, std::numeric_limits<float>::quiet_NaN(), 70.f, 2.0006f;
  const auto d = gkc::to_depth_units(m);
  CHECK(d(0, 0) == 1234);
  CHECK(d(0, 1) == 0);
  CHECK(d(0, 2) == 0);
  CHECK(d(0, 3) == 0);
  CHECK(d(0, 4) == 65535);  // saturates
  CHECK(d(0, 5) == 2001);
  CHECK_THROWS_AS(gkc::to_depth_units(m, 0.0), std::invalid_argument);
}
