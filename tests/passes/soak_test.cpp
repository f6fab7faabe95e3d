// Rendering 1000 small frames in one process, as a unit-test suite would: no growth in memory.
#include "raster/rasterizer.hpp"
#include "scenes/demo_scenes.hpp"
#include "scenes/scene_renderer.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>

using namespace tessera;

namespace {
long rssKiB() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4; // 4 KiB pages
}
} // namespace

TEST_CASE("1000 small frames in one process do not grow memory", "[passes][soak]") {
  auto device = createDevice();
  SceneRenderer r(*device);
  Scene s = postShowcaseScene(); // bloom, tone map, grade, FXAA: many transient targets per frame
  FrameSettings fs = s.settings;
  fs.width = 32, fs.height = 18;
  auto gpu = r.upload(s, fs);
  for (int i = 0; i < 50; ++i) r.render(gpu, fs); // warm up allocator pools
  long before = rssKiB();
  for (int i = 0; i < 1000; ++i) r.render(gpu, fs);
  long after = rssKiB();
  std::printf("soak: RSS %ld KiB before, %ld KiB after 1000 frames (%+ld KiB)\n", before, after,
              after - before);
  // A leak of even one 32x18 rgba16float target per frame would add 4.5 MiB.
  REQUIRE(after - before < 1024);
}
