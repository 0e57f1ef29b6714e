// Rendering one noisy depth frame of the walking body (ray casting + noise model), per camera
// resolution. Items = pixels.
#include <gkc/render.hpp>

#include <benchmark/benchmark.h>

namespace {

namespace r = gkc::render;

void render_frame(benchmark::State& state, r::Intrinsics intrinsics) {
  const r::Motion motion = r::procedural_motion(r::MotionKind::walk, 12, /*seed=*/1);
  const r::SequenceOptions options = r::default_sequence_options(r::RigKind::body, intrinsics);
  r::RigFrames frames;
  r::forward_kinematics(motion.rig, motion.poses.back(), frames);
  r::Scene scene;
  r::DepthImage out;
  r::DepthImageMetres exact;
  std::mt19937_64 rng(7);
  for (auto _ : state) {
    r::build_scene(motion.rig, frames, options.scene, scene);
    r::render_depth(scene, options.camera, options.noise, rng, out, exact);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * intrinsics.width * intrinsics.height);
}

BENCHMARK_CAPTURE(render_frame, 176x144, r::smmc10_tof_intrinsics())->Name("render/176x144")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(render_frame, 320x240, r::qvga_intrinsics())->Name("render/320x240")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(render_frame, 512x424, r::kinect_v2_intrinsics())->Name("render/512x424")->Unit(benchmark::kMicrosecond);

}  // namespace
