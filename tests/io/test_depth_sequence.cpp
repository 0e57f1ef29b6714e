// Depth sequence folders: write -> read, and every malformed intrinsics.txt case.
#include <catch2/catch.hpp>

#include <gkc/io/depth_sequence.hpp>

#include "depth_io_test_files.hpp"

TEST_CASE("depth sequence write -> read round trip", "[io][depth_sequence]") {
  gkc_test::ScratchDir dir("seq_rt");
  const std::string folder = dir.file("seq");
  auto k = gkc::kinect_v2_intrinsics<double>();
  k.fx = 365.123456789012;  // round-trip precision
  gkc::write_depth_sequence_info(folder, k, 29.97, 3);
  const auto info = gkc::read_depth_sequence_info(folder + "/intrinsics.txt");
  CHECK(info.intrinsics.fx == k.fx);
  CHECK(info.intrinsics.fy == k.fy);
  CHECK(info.intrinsics.cx == k.cx);
  CHECK(info.intrinsics.cy == k.cy);
  CHECK(info.intrinsics.depth_scale == k.depth_scale);
  CHECK(info.intrinsics.width == 512);
  CHECK(info.intrinsics.height == 424);
  CHECK(info.fps == 29.97);
  CHECK(info.frame_count == 3);
#ifdef GKC_HAVE_PNG
  std::vector<gkc::DepthImage<std::uint16_t>> frames;
  for (int i = 0; i < 3; ++i) {
    frames.push_back(gkc::DepthImage<std::uint16_t>::Constant(424, 512, std::uint16_t(1000 + i)));
    frames.back()(i, 2 * i) = 0;
    gkc::write_depth_frame(folder, std::size_t(i), frames.back());
  }
  gkc_test::write_text(folder + "/notes.txt", "not a frame");
  const auto seq = gkc::read_depth_sequence(folder);
  REQUIRE(seq.size() == 3);
  CHECK(seq.frames[1].filename() == "depth_000001.png");
  for (std::size_t i = 0; i < 3; ++i) CHECK((gkc::read_depth_frame(seq, i) == frames[i]).all());
  CHECK_THROWS_AS(gkc::read_depth_frame(seq, 3), std::out_of_range);

  // A frame of the wrong size.
  gkc::write_depth_frame(folder, 1, gkc::DepthImage<std::uint16_t>::Constant(10, 10, 5));
  CHECK_THROWS_WITH(gkc::read_depth_frame(seq, 1),
                    Catch::Contains("depth_000001.png") && Catch::Contains("frame is 10 x 10 but intrinsics.txt says 512 x 424"));
  // frame_count disagreeing with the folder.
  std::filesystem::remove(folder + "/depth_000002.png");
  CHECK_THROWS_WITH(gkc::read_depth_sequence(folder), Catch::Contains("frame_count = 3 but the folder has 2 frames"));
#endif
  CHECK(gkc::depth_frame_path("f", 12).string() == "f/depth_000012.png");
  CHECK_THROWS_AS(gkc::write_depth_sequence_info(folder, gkc::PinholeIntrinsics<double>{}), std::invalid_argument);
  CHECK_THROWS_AS(gkc::write_depth_sequence_info(folder, k, 30, 0, "a/b"), std::invalid_argument);
}

TEST_CASE("intrinsics.txt: malformed files name the file, line and problem", "[io][depth_sequence]") {
  gkc_test::ScratchDir dir("seq_bad");
  const std::string f = dir.file("intrinsics.txt");
  const std::string good = "# camera\nwidth = 4\nheight = 3\nfx = 2\nfy = 2 # comment\ncx = 1.5\ncy = 1\n";
  gkc_test::write_text(f, good);
  const auto ok = gkc::read_depth_sequence_info(f);
  CHECK(ok.intrinsics.fy == 2);
  CHECK(ok.intrinsics.depth_scale == 0.001);  // default
  CHECK(ok.fps == 30);                        // default
  auto fails = [&](const std::string& text, const std::string& what) {
    gkc_test::write_text(f, text);
    CHECK_THROWS_WITH(gkc::read_depth_sequence_info(f), Catch::Contains(f) && Catch::Contains(what));
  };
  fails(good + "fx 3\n", ":8: expected 'key = value'");
  fails(good + "focal = 3\n", ":8: unknown key 'focal'");
  fails(good + "fx = 3\n", ":8: duplicate key 'fx' (first on line 4)");
  fails(good + "depth_scale =\n", ":8: empty value for 'depth_scale'");
  fails(good + "fps = fast\n", ":8: 'fps': cannot parse 'fast'");
  fails(good + "fps = -1\n", ":8: 'fps' must be > 0");
  fails(good + "frame_count = 2.5\n", ":8: 'frame_count': expected a positive integer");
  fails("width = 4\nheight = 3\nfx = 2\nfy = 2\ncx = 1\n", "missing required key 'cy'");
  fails("width = 0\nheight = 3\nfx = 2\nfy = 2\ncx = 1\ncy = 1\n", ":1: 'width': expected a positive integer");
  fails("width = 4\nheight = 3\nfx = -2\nfy = 2\ncx = 1\ncy = 1\n", "fx = -2");
  fails("width = 4\nheight = 3\nfx = nan\nfy = 2\ncx = 1\ncy = 1\n", "'fx': cannot parse 'nan'");
  CHECK_THROWS_WITH(gkc::read_depth_sequence_info(dir.file("none.txt")), Catch::Contains("cannot open"));
  CHECK_THROWS_WITH(gkc::read_depth_sequence(dir.file("nofolder")), Catch::Contains("not a directory"));
  std::filesystem::create_directories(dir.path / "empty");
  CHECK_THROWS_WITH(gkc::read_depth_sequence((dir.path / "empty").string()), Catch::Contains("missing"));
  gkc_test::write_text((dir.path / "empty" / "intrinsics.txt").string(), good);
  CHECK_THROWS_WITH(gkc::read_depth_sequence((dir.path / "empty").string()), Catch::Contains("no frames depth_*.png"));
}
