// tessera-accuracy: what each accuracy knob buys, and what it costs. For each knob, renders a
// sample scene at every setting and at a ground-truth setting, and reports PSNR and max error
// against the ground truth next to the frame time; writes docs/accuracy.md and an SVG plot.
#include "render_job.hpp"

#include "core/image_compare.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <malloc.h>

namespace fs = std::filesystem;
using namespace tessera;
using namespace tessera::cli;

namespace {

struct Setting {
  std::string label;
  RenderOptions opt;
};
struct Row {
  std::string knob, scene, label;
  double ms = 0, psnr = 0, maxAbs = 0;
  bool truth = false;
};

RenderOptions base(const std::string& scene, const std::string& size, const fs::path& out,
                   const std::string& name) {
  RenderOptions o;
  o.scene = scene;
  o.size = size;
  o.quiet = true;
  o.exrFloat = true; // 32-bit float output, so half rounding does not hide small errors
  o.output = (out / (name + ".exr")).string();
  return o;
}

double timedRender(const RenderOptions& o, int repeats) {
  double best = 1e30;
  for (int i = 0; i < repeats; ++i) {
    RenderSummary s;
    runRender(o, &s);
    best = std::min(best, s.ms); // the least-disturbed run on a shared machine
  }
  return best;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Accuracy versus time for each knob", "tessera-accuracy"};
  std::string out = "build/accuracy", report, size = "1920x1080";
  int repeats = 2;
  app.add_option("--out", out)->capture_default_str();
  app.add_option("--report", report, "Markdown report (docs/accuracy.md)");
  app.add_option("--size", size, "Frame size")->capture_default_str();
  app.add_option("--repeats", repeats, "Renders per setting (the fastest counts)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  fs::create_directories(out);
  // Freed render targets stay in this process's heap (glibc would unmap allocations above its
  // mmap threshold and trim the heap top), so the repeats after the first reuse pages already
  // touched: the fastest run then times the rendering, not the kernel's first touch of a
  // deferred frame's ~100 MiB of targets (on this VM about 2.7 ms per MiB, measured with a plain
  // memset: 700 ms for 256 MiB, 9 ms the second time), which would hide what each knob costs.
  mallopt(M_MMAP_MAX, 0); // no allocation gets its own mapping (unmapped again when freed)
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max()); // the heap is never trimmed

  struct Knob {
    std::string name, scene, note;
    std::vector<Setting> settings; // the last is the ground truth
  };
  std::vector<Knob> knobs;
  auto S = [&](const std::string& knob, const std::string& scene, const std::string& label,
               auto edit) {
    Setting st{label, base(scene, size, out, knob + "-" + label)};
    edit(st.opt);
    return st;
  };
  {
    // At 1920x1080, 4x4 is the densest supersampling the frame limit allows (8192^2 pixels
    // rendered: 8x8 would be 15360x8640).
    Knob k{"anti-aliasing",
           "demo",
           "ground truth: 4x4 supersampling (16 samples per pixel, box filter)",
           {}};
    k.settings.push_back(S(k.name, k.scene, "msaa1", [](RenderOptions& o) { o.msaa = 1; }));
    k.settings.push_back(S(k.name, k.scene, "msaa4", [](RenderOptions& o) { o.msaa = 4; }));
    k.settings.push_back(S(k.name, k.scene, "ss2x2", [](RenderOptions& o) { o.supersample = 2; }));
    k.settings.push_back(S(k.name, k.scene, "ss3x3", [](RenderOptions& o) { o.supersample = 3; }));
    k.settings.push_back(S(k.name, k.scene, "ss4x4", [](RenderOptions& o) { o.supersample = 4; }));
    knobs.push_back(k);
  }
  {
    Knob k{"texture-filtering", "demo", "ground truth: 16x anisotropic with 4x4 supersampling", {}};
    for (const char* f : {"nearest", "bilinear", "trilinear", "aniso4", "aniso16"})
      k.settings.push_back(S(k.name, k.scene, f, [f](RenderOptions& o) { o.filter = f; }));
    k.settings.push_back(S(k.name, k.scene, "aniso16-ss4x4",
                           [](RenderOptions& o) { o.filter = "aniso16", o.supersample = 4; }));
    knobs.push_back(k);
  }
  {
    Knob k{"ssao-samples", "ssao", "ground truth: 64 samples", {}};
    for (uint32_t n : {4u, 8u, 16u, 32u, 64u})
      k.settings.push_back(
          S(k.name, k.scene, std::to_string(n), [n](RenderOptions& o) { o.ssaoSamples = n; }));
    knobs.push_back(k);
  }
  {
    Knob k{"ssr-steps", "reflections", "ground truth: 512 steps", {}};
    for (uint32_t n : {16u, 32u, 64u, 128u, 512u})
      k.settings.push_back(
          S(k.name, k.scene, std::to_string(n), [n](RenderOptions& o) { o.ssrSteps = n; }));
    knobs.push_back(k);
  }
  {
    Knob k{"subpixel-bits", "demo", "ground truth: 8 bits with 4x4 supersampling", {}};
    k.settings.push_back(S(k.name, k.scene, "4", [](RenderOptions& o) { o.subpixelBits = 4; }));
    k.settings.push_back(S(k.name, k.scene, "8", [](RenderOptions& o) { o.subpixelBits = 8; }));
    k.settings.push_back(S(k.name, k.scene, "8-ss4x4",
                           [](RenderOptions& o) { o.subpixelBits = 8, o.supersample = 4; }));
    knobs.push_back(k);
  }
  {
    Knob k{"texel-weights", "demo", "ground truth: exact weights with 4x4 supersampling", {}};
    k.settings.push_back(
        S(k.name, k.scene, "8-bit", [](RenderOptions& o) { o.exactTexelWeights = false; }));
    k.settings.push_back(
        S(k.name, k.scene, "exact", [](RenderOptions& o) { o.exactTexelWeights = true; }));
    k.settings.push_back(S(k.name, k.scene, "exact-ss4x4", [](RenderOptions& o) {
      o.exactTexelWeights = true, o.supersample = 4;
    }));
    knobs.push_back(k);
  }
  for (const char* scene : {"demo", "ssao"}) { // forward and deferred PBR
    Knob k{"shading-arithmetic",
           scene,
           "ground truth: the double-precision reference (PBR shading in double)",
           {}};
    for (const char* a : {"fast", "exact", "reference"})
      k.settings.push_back(
          S(k.name + "-" + scene, k.scene, a, [a](RenderOptions& o) { o.arithmetic = a; }));
    knobs.push_back(k);
  }

  std::vector<Row> rows;
  for (auto& k : knobs) {
    std::vector<double> times;
    for (auto& st : k.settings) times.push_back(timedRender(st.opt, repeats));
    Image truth = readImage(k.settings.back().opt.output);
    for (size_t i = 0; i < k.settings.size(); ++i) {
      Image img = readImage(k.settings[i].opt.output);
      ImageDiff d = compareImages(img, truth);
      rows.push_back({k.name, k.scene, k.settings[i].label, times[i], d.psnr, d.maxAbs,
                      i + 1 == k.settings.size()});
      std::fprintf(stderr, "%-18s %-14s %8.1f ms  PSNR %6.2f dB  max %.4f\n", k.name.c_str(),
                   k.settings[i].label.c_str(), times[i], d.psnr, d.maxAbs);
    }
  }

  // Error versus time: one SVG panel per knob.
  const int W = 380, H = 240, l = 50, b = 36;
  std::ofstream svg(fs::path(out) / "accuracy.svg");
  int cols = 2, rowsN = int((knobs.size() + 1) / 2);
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << cols * W << "' height='" << rowsN * H
      << "' font-family='sans-serif' font-size='10'>\n<rect width='100%' height='100%' "
         "fill='white'/>\n";
  for (size_t ki = 0; ki < knobs.size(); ++ki) {
    int ox = int(ki % 2) * W, oy = int(ki / 2) * H;
    double tmax = 1, pmax = 10, pmin = 1e9;
    for (auto& r : rows)
      if (r.knob == knobs[ki].name && r.scene == knobs[ki].scene && !r.truth)
        tmax = std::max(tmax, r.ms), pmax = std::max(pmax, r.psnr), pmin = std::min(pmin, r.psnr);
    pmin = std::floor(std::min(pmin, pmax) - 2), pmax = std::ceil(pmax + 2);
    auto X = [&](double t) { return ox + l + t / tmax * (W - l - 30); };
    auto Y = [&](double p) { return oy + H - b - (p - pmin) / (pmax - pmin) * (H - b - 30); };
    svg << "<text x='" << ox + l << "' y='" << oy + 16 << "' font-weight='bold'>" << knobs[ki].name
        << " (" << knobs[ki].scene << ")</text>\n<line x1='" << ox + l << "' y1='" << oy + H - b
        << "' x2='" << ox + W - 20 << "' y2='" << oy + H - b << "' stroke='black'/>\n<line x1='"
        << ox + l << "' y1='" << oy + H - b << "' x2='" << ox + l << "' y2='" << oy + 26
        << "' stroke='black'/>\n<text x='" << ox + W / 2 << "' y='" << oy + H - 8
        << "'>frame time (ms)</text>\n<text x='" << ox + 4 << "' y='" << oy + 30
        << "'>PSNR dB</text>\n";
    for (auto& r : rows)
      if (r.knob == knobs[ki].name && r.scene == knobs[ki].scene && !r.truth)
        svg << "<circle cx='" << X(r.ms) << "' cy='" << Y(r.psnr)
            << "' r='4' fill='#2b7bba'/><text x='" << X(r.ms) + 5 << "' y='" << Y(r.psnr) - 4
            << "'>" << r.label << fmt::format(" ({:.0f} ms, {:.1f} dB)", r.ms, r.psnr)
            << "</text>\n";
  }
  svg << "</svg>\n";

  if (!report.empty()) {
    std::ofstream md(report);
    md << "# Accuracy versus time\n\nGenerated by `tools/accuracy` (do not edit by hand): every "
          "knob's settings rendered at "
       << size
       << " on this machine (2 cores), error against the knob's ground truth as PSNR (RGBA in [0, "
          "1], higher is better) "
          "and maximum absolute error, next to the frame time (the fastest of "
       << repeats
       << " runs in one process, scene upload included; memory freed by a run stays in the "
          "process, so later runs do not pay the first touch of their targets' pages).\n\n![error "
          "versus time](accuracy/accuracy.svg)\n\n";
    std::string current;
    for (auto& k : knobs) {
      md << "## " << k.name << " (" << k.scene << ")\n\n"
         << k.note << ".\n\n| setting | ms | PSNR (dB) | max abs error |\n|---|---|---|---|\n";
      for (auto& r : rows)
        if (r.knob == k.name && r.scene == k.scene)
          md << fmt::format("| {}{} | {:.1f} | {} | {:.4f} |\n", r.label,
                            r.truth ? " (ground truth)" : "", r.ms,
                            r.truth ? std::string("-") : fmt::format("{:.2f}", r.psnr), r.maxAbs);
      md << "\n";
    }
    md << "## Knobs\n\n"
       << "| knob | CLI | API |\n|---|---|---|\n"
       << "| anti-aliasing | `--msaa 1|4`, `--supersample N` (N x N samples, box filter) | "
          "`FrameSettings::msaa`; supersampling is the CLI's |\n"
       << "| SSAO | `--ssao-samples 4..64`, `--ssao-radius R` | `FrameSettings::ssao` |\n"
       << "| SSR | `--ssr-steps N`, `--ssr-thickness T` | `FrameSettings::ssr` |\n"
       << "| texture filtering | `--filter nearest|bilinear|trilinear|aniso2..aniso16` | "
          "`SamplerDescriptor` per material |\n"
       << "| subpixel precision | `--subpixel-bits 4|8` | `RasterOptions::subpixelBits` |\n"
       << "| bilinear weights | `--exact-texel-weights` (default: 8 sub-texel bits) | "
          "`RasterOptions::exactTexelWeights` |\n"
       << "| shading arithmetic | `--arithmetic exact|fast|reference` | "
          "`FrameSettings::arithmetic` (`shaders::ShadingArithmetic`) |\n\n"
       << "Shading arithmetic applies to the PBR entry points (fs_main, fs_gbuffer, fs_deferred): "
          "**exact** is IEEE float "
          "with correctly rounded sqrt and libm's exp/log2/pow (what the WGSL means); **fast** "
          "replaces sqrt, inverseSqrt, "
          "exp, exp2, log2 and pow by the approximations of `shading/fast_math.hpp` (bounds stated "
          "there and tested in "
          "tests/shading/arithmetic_test.cpp: inverseSqrt 1.8e-3 relative, log2 3e-6 absolute, "
          "exp2 3e-7 relative); "
          "**reference** runs the same shader code in double precision (texture filtering and "
          "attachment formats are "
          "unchanged, so it isolates the shading arithmetic). Post passes always use exact float. "
          "In the PBR shaders the approximated functions are sqrt and inverseSqrt, which this CPU "
          "runs as vector "
          "instructions, so fast mode buys no time here (in the tables it is no faster than exact, "
          "within the run-to-run noise or slower: its approximations "
          "are not cheaper than a vector sqrt), and the double reference costs somewhat more than "
          "float (double "
          "lanes fill twice the registers); fast mode's error sits in the sharpest highlights "
          "(alpha near 1e-3), "
          "where inverseSqrt's 1.8e-3 relative error moves N.H by more than the GGX lobe is "
          "wide.\n\n"
       << "Bilinear weights: by default each texel-space coordinate is rounded to 8 sub-texel "
          "bits before it is split into taps and weights, as GPU samplers do (D3D11 requires 8 "
          "bits; Vulkan implementations report them as subTexelPrecisionBits); "
          "`--exact-texel-weights` keeps the float weight of the exact coordinate. The rounding "
          "moves a bilinear result by at most 1/512 of its texels' difference, which the demo's "
          "PSNR does not resolve. Its time is in passes that sample one texel per pixel, where "
          "every weight rounds to 0 and one tap is read instead of four (the full-screen "
          "workload of docs/performance.md); the demo has no such pass over an rgba8 texture, "
          "so its two times differ only by noise.\n\n"
       << "## Numerical limits, as implemented\n\n"
       << "- BRDF: alpha = roughness^2 is clamped to >= 1e-3 (`shading/brdf.hpp`), so the GGX peak "
          "stays below 3.2e5; the "
          "GGX denominator is evaluated as (1 - N.H)(1 + N.H) + (N.H)^2 alpha^2, which is exact "
          "where the spec's form "
          "cancels. Light from below the surface (N.L <= 0) adds nothing.\n"
       << "- Normals, tangents and normal-map texels that are zero-length fall back to the "
          "geometric normal (never NaN).\n"
       << "- Texture coordinates that are NaN or infinite sample as 0; texel indices are 64-bit, "
          "so u = 1e6 with repeat "
          "wraps exactly; zero or infinite derivatives give finite, clamped LODs.\n"
       << "- Clipping uses a guard band of 32 w in x and y; vertices snap to 8 (or 4) subpixel "
          "bits with 64-bit edge "
          "functions, exact up to 16384x16384 targets.\n"
       << "- Tone mapping and bloom map NaN to 0 and +Inf to 65504 before their curves; additive "
          "blending that overflows "
          "rgba16float stores +Inf, as IEEE rounding requires.\n"
       << "- White furnace (tests/shading/brdf_test.cpp): the spec's conductor loses energy with "
          "roughness (albedo 0.307 "
          "at roughness 1, normal incidence) but never gains; the spec's dielectric mix reflects "
          "up to 1.19 at grazing view "
          "for smooth surfaces, a property of the glTF formula the test measures and bounds.\n";
  }
  return 0;
}
