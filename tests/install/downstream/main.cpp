// Renders the built-in demo scene at 32x18 through the installed library; exits 0 when the frame
// has lit pixels.
#include <core/image.hpp>
#include <raster/rasterizer.hpp>
#include <scenes/demo_scenes.hpp>
#include <scenes/scene_renderer.hpp>

#include <cstdio>

int main() {
  auto device = tessera::createDevice();
  tessera::SceneRenderer renderer(*device);
  tessera::Scene scene = tessera::demoSpheresScene(16, 8);
  tessera::FrameSettings s = scene.settings;
  s.width = 32, s.height = 18;
  auto out = renderer.render(renderer.upload(scene, s), s);
  tessera::Image img = tessera::readTexture(*out.color);
  int lit = 0;
  for (float v : img.rgba) lit += v > 0.05f;
  std::printf("downstream: %d lit channels\n", lit);
  return lit > 100 ? 0 : 1;
}
