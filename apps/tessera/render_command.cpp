// tessera render [SCENE] [-o OUT] [--size WxH] [--threads N] [--effects LIST|none] [--msaa 1|4]
//                [--aov LIST] [--explain] [--stats] [--quiet]
#include "cli_util.hpp"
#include "commands.hpp"
#include "render_job.hpp"

#include "core/image.hpp"
#include "raster/pixel_history.hpp"
#include "raster/rasterizer.hpp"
#include "scenes/demo_scenes.hpp"
#include "scenes/scene_loader.hpp"
#include "scenes/scene_renderer.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <glm/glm.hpp>
#include <sstream>

namespace tessera::cli {

std::function<int()> addRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* r = app.add_subcommand("render", "Render a scene to an image");
  r->add_option(
      "scene", o->scene,
      "Scene: .gltf, .glb or .json scene file, or a built-in name (demo, ssao, reflections, post). "
      "Default: the built-in demo");
  r->add_option("-o,--output", o->output,
                "Output image: .png (8-bit sRGB) or .exr (linear half float)")
      ->capture_default_str();
  r->add_option("--size", o->size, "Output size WxH (default: the scene's, else 640x360)");
  r->add_option("--threads", o->threads,
                "Worker threads (0 = all cores); output is identical for every value")
      ->capture_default_str();
  r->add_option("--effects", o->effects,
                "Effects: comma list of ssao,ssr,bloom,tonemap,grade,fxaa, or none");
  r->add_option("--msaa", o->msaa, "Samples per pixel: 1 or 4 (default: the scene's, else 1)");
  r->add_option("--aov", o->aov, "Extra EXR layers: comma list of depth,normal,albedo,ao");
  r->add_flag("--explain", o->explain, "Print the compiled frame graph and exit without rendering");
  r->add_flag("--stats", o->stats, "Print time per pass and per stage, and peak memory");
  r->add_flag("--quiet", o->quiet, "Print nothing on success");
  r->add_option("--supersample", o->supersample,
                "Accuracy: N x N samples per pixel, box-filtered (ground truth)");
  r->add_option("--filter", o->filter,
                "Accuracy: texture filtering for every material: nearest, bilinear, trilinear, "
                "aniso2..aniso16");
  r->add_option("--ssao-samples", o->ssaoSamples, "Accuracy: SSAO kernel size (1..64)");
  r->add_option("--ssao-radius", o->ssaoRadius, "Accuracy: SSAO radius (world units)");
  r->add_option("--ssr-steps", o->ssrSteps, "Accuracy: SSR ray-march steps");
  r->add_option("--ssr-thickness", o->ssrThickness, "Accuracy: SSR hit thickness (world units)");
  r->add_flag("--exr-float", o->exrFloat,
              "EXR channels as 32-bit float (rendered in rgba32float) instead of half");
  r->add_option("--arithmetic", o->arithmetic,
                "Accuracy: PBR shading arithmetic: exact (IEEE float, libm), fast "
                "(approximations), reference (double)");
  r->add_option("--subpixel-bits", o->subpixelBits,
                "Accuracy: vertex snapping precision, 4 or 8 bits (default 8)");
  r->add_flag("--exact-texel-weights", o->exactTexelWeights,
              "Accuracy: bilinear weights of the exact coordinate (default: 8 sub-texel bits, as "
              "GPUs filter)");
  r->add_option("--pixel", o->pixel,
                "Pixel history: every event of the frame at X,Y[,SAMPLE], as a table on stdout");
  r->add_option("--pixel-json", o->pixelJson,
                "With --pixel: also write the history as JSON to FILE");
  r->add_option(
      "--debug-pixel", o->debugPixel,
      "Run the scalar reference shaders for X,Y and call tessera_debug_fragment() first (for gdb)");
  return [o] { return runRender(*o); };
}

} // namespace tessera::cli
