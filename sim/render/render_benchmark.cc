// Rendering and encoding throughput of the off-screen renderer (items/s = frames/s).
// Wall-clock time: llvmpipe rasterises and ffmpeg encodes on other threads.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "sim/render/renderer.h"
#include "sim/render/test_scene.h"
#include "sim/render/video_writer.h"

namespace naowalk::render {
namespace {

// Standing Nao, follow camera, overlays and HUD on, at the given size.
void BM_RenderStanding(benchmark::State& state) {
  RenderOptions options;
  options.width = static_cast<int>(state.range(0));
  options.height = static_cast<int>(state.range(1));
  Renderer renderer(options);
  naowalk::sim::SceneSnapshot scene = testing::StandingNao();
  for (auto _ : state) {
    scene.time_s += 0.04;
    benchmark::DoNotOptimize(renderer.Render(scene));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderStanding)->Args({640, 480})->Args({320, 240})->Unit(benchmark::kMillisecond)->UseRealTime();

// Piping one rendered 640x480 frame to ffmpeg (libx264 veryfast). ffmpeg encodes in
// parallel, so this measures the sustained rate once its buffers are full; Close() (the
// final flush) is outside the timed loop.
void BM_EncodeFrame(benchmark::State& state) {
  RenderOptions options;
  Renderer renderer(options);
  const Image frame = renderer.Render(testing::StandingNao());
  const std::string path = "/tmp/naowalk_render_benchmark_" + std::to_string(getpid()) + ".mp4";
  {
    VideoWriter writer(path, frame.width, frame.height, 25.0);
    for (auto _ : state) writer.AddFrame(frame);
    state.SetItemsProcessed(state.iterations());
    writer.Close();
  }
  std::remove(path.c_str());
}
BENCHMARK(BM_EncodeFrame)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

// Render + encode, the cost per frame of making a video.
void BM_RenderAndEncode(benchmark::State& state) {
  RenderOptions options;
  Renderer renderer(options);
  naowalk::sim::SceneSnapshot scene = testing::StandingNao();
  const std::string path = "/tmp/naowalk_render_benchmark_re_" + std::to_string(getpid()) + ".mp4";
  {
    VideoWriter writer(path, options.width, options.height, 25.0);
    for (auto _ : state) {
      scene.time_s += 0.04;
      writer.AddFrame(renderer.Render(scene));
    }
    state.SetItemsProcessed(state.iterations());
    writer.Close();
  }
  std::remove(path.c_str());
}
BENCHMARK(BM_RenderAndEncode)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

}  // namespace
}  // namespace naowalk::render
