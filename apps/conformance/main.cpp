// tessera-conformance: renders every conformance case with Tessera, replays the captured trace on
// Dawn (tools/dawn-replay), compares each target and writes the report. Exit 1 when a case is
// outside its tolerance (or the replay fails), 0 otherwise.
#include "cases.hpp"
#include "cli_util.hpp"

#include "core/trace_reader.hpp"
#include "core/trace_recorder.hpp"
#include "raster/pixel_history.hpp"
#include "raster/rasterizer.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

namespace fs = std::filesystem;
using namespace tessera;
using namespace tessera::conformance;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
TextureFormat parseFormat(const std::string& s) {
  for (int f = 1; f <= int(TextureFormat::Depth32Float); ++f)
    if (toString(TextureFormat(f)) == s) return TextureFormat(f);
  throw std::runtime_error("unknown format " + s);
}
// The image for viewing: depth shown as grey; float values clamped.
void savePng(const fs::path& p, const Image& img) { writeImage(p.string(), img); }
} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Conformance: Tessera against Dawn (WebGPU) on the same frames",
               "tessera-conformance"};
  std::string out = "conformance-out", wgsl, replay, backend = "swiftshader", baseline, report,
              goldenDir, only;
  bool updateGoldens = false;
  uint32_t subpixelBits = 8;
  std::string workloadSize = "1920x1080";
  app.add_option("--out", out, "Working directory for traces, readbacks and difference images")
      ->capture_default_str();
  app.add_option("--wgsl", wgsl, "The shading/wgsl folder")->required();
  app.add_option("--replay", replay, "Command that runs the Dawn replay (node .../replay.mjs)")
      ->required();
  app.add_option("--backend", backend, "Dawn backend: swiftshader or llvmpipe")
      ->capture_default_str();
  app.add_option("--baseline", baseline,
                 "Second Dawn backend (llvmpipe): whole frames must agree with --backend at least "
                 "as well as it does");
  app.add_option("--report", report, "Markdown report to write (e.g. docs/conformance.md)");
  app.add_option("--golden-dir", goldenDir,
                 "With --update-goldens: where to store Dawn's readbacks");
  app.add_flag("--update-goldens", updateGoldens,
               "Store Dawn's readbacks as the offline test suite's goldens");
  app.add_option(
         "--subpixel-bits", subpixelBits,
         "Tessera's subpixel precision for the run (WebGPU leaves it to the implementation; "
         "SwiftShader snaps to 4 bits)")
      ->capture_default_str();
  app.add_option("--workload-size", workloadSize, "Size of the whole-frame workloads")
      ->capture_default_str();
  app.add_option("--only", only, "Run only cases whose name matches this regex");
  CLI11_PARSE(app, argc, argv);

  uint32_t ww = 0, wh = 0;
  try {
    cli::parseSize(workloadSize, ww, wh, "--workload-size");
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "tessera-conformance: %s\n", e.what());
    return 2;
  }
  setWorkloadSize(ww, wh);
  fs::create_directories(fs::path(out) / "traces");
  std::vector<const Case*> cases;
  std::string traceList;
  auto t0 = std::chrono::steady_clock::now();
  for (const Case& c : allCases()) {
    if (!only.empty() && !std::regex_search(c.name, std::regex(only))) continue;
    RasterOptions ro;
    ro.subpixelBits = subpixelBits;
    auto device = createDevice(ro);
    TraceRecorder rec;
    device->setRecorder(&rec);
    auto targets = c.run(*device);
    fs::path tdir = fs::path(out) / "tessera" / c.name;
    fs::create_directories(tdir);
    for (auto& t : targets) {
      rec.readback(*t.texture, t.name);
      std::ofstream(tdir / (t.name + ".bin"), std::ios::binary) << rawBytes(*t.texture);
      std::ofstream(tdir / (t.name + ".json")) << nlohmann::json{
          {"format", std::string(toString(t.texture->format()))},
          {"width", t.texture->width()},
          {"height", t.texture->height()}}.dump();
    }
    std::string stem = (fs::path(out) / "traces" / c.name).string();
    rec.write(stem);
    // Self-check: the trace reads back cleanly before any replay sees it.
    readTrace(slurp(stem + ".json"), fs::file_size(stem + ".bin"));
    traceList += " '" + stem + ".json'";
    cases.push_back(&c);
  }
  double tesseraMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  fs::remove_all(fs::path(out) / "dawn");
  fs::remove_all(fs::path(out) / "baseline");
  std::string cmd = replay + " --backend " + backend + " --wgsl '" + wgsl + "' --out '" +
                    (fs::path(out) / "dawn").string() + "'" + traceList;
  std::fprintf(stderr,
               "conformance: %zu cases rendered by Tessera in %.0f ms; replaying on Dawn (%s)...\n",
               cases.size(), tesseraMs, backend.c_str());
  int rc = std::system(cmd.c_str());
  if (rc != 0)
    std::fprintf(
        stderr, "conformance: the replay reported errors (exit %d); cases without readbacks fail\n",
        rc);
  if (!baseline.empty()) {
    std::string workloads;
    for (const Case* c : cases)
      if (c->group == "workload")
        workloads += " '" + (fs::path(out) / "traces" / c->name).string() + ".json'";
    std::string bcmd = replay + " --backend " + baseline + " --wgsl '" + wgsl + "' --out '" +
                       (fs::path(out) / "baseline").string() + "'" + workloads + " 2>/dev/null";
    if (std::system(bcmd.c_str()) != 0)
      std::fprintf(stderr,
                   "conformance: the %s baseline could not replay every workload (those use the "
                   "fixed bounds)\n",
                   baseline.c_str());
  }

  std::string table = "| case | target | max abs | RMS | PSNR (dB) | > 1/255 | > 0.05 | tolerance "
                      "| result |\n|---|---|---|---|---|---|---|---|---|\n";
  int failures = 0, total = 0;
  std::string freedoms, histories;
  for (const Case* c : cases) {
    fs::path ddir = fs::path(out) / "dawn" / c->name;
    nlohmann::json manifest;
    try {
      manifest = nlohmann::json::parse(slurp(ddir / "readback.json"));
    } catch (...) {
      table += fmt::format("| {} | - | - | - | - | - | - | {} | **replay failed** |\n", c->name,
                           c->tolerance.describe());
      ++failures, ++total;
      continue;
    }
    for (auto& r : manifest["readback"]) {
      std::string name = r["name"];
      TextureFormat f = parseFormat(r["format"]);
      uint32_t w = r["width"], h = r["height"];
      Image dawn = decodeRaw(slurp(ddir / (name + ".bin")), f, w, h);
      Image ours = decodeRaw(slurp(fs::path(out) / "tessera" / c->name / (name + ".bin")), f, w, h);
      ImageDiff d = compareImages(ours, dawn, f != TextureFormat::RGBA16Float);
      Tolerance tol = c->tolerance;
      std::string baseNote;
      fs::path bfile = fs::path(out) / "baseline" / c->name / (name + ".bin");
      bool baselineOk = false;
      if (fs::exists(fs::path(out) / "baseline" / c->name / "readback.json"))
        baselineOk = nlohmann::json::parse(
                         slurp(fs::path(out) / "baseline" / c->name / "readback.json"))["errors"]
                         .empty();
      if (c->group == "workload" && !baseline.empty() && fs::exists(bfile) && baselineOk) {
        // The bar: agree with the primary backend at least as well as the baseline backend does.
        ImageDiff b = compareImages(decodeRaw(slurp(bfile), f, w, h), dawn);
        tol.minPsnr = std::min(tol.minPsnr, b.psnr);
        tol.maxFractionOver0p05 = std::max(tol.maxFractionOver0p05, b.fractionOver0p05());
        baseNote = fmt::format(" ({} vs {}: {:.1f} dB, {:.3f}% > 0.05)", baseline, backend, b.psnr,
                               100 * b.fractionOver0p05());
      }
      bool ok = tol.accepts(d);
      failures += !ok, ++total;
      fs::path img = fs::path(out) / "images";
      fs::create_directories(img);
      savePng(img / (c->name + "-" + name + "-tessera.png"), ours);
      savePng(img / (c->name + "-" + name + "-dawn.png"), dawn);
      savePng(img / (c->name + "-" + name + "-diff.png"), differenceImage(ours, dawn));
      table += fmt::format("| {} | {} | {:.5f} | {:.6f} | {} | {:.3f}% | {:.3f}% | {} | {} |\n",
                           c->name, name, d.maxAbs, d.rms,
                           std::isinf(d.psnr) ? std::string("inf") : fmt::format("{:.1f}", d.psnr),
                           100 * d.fractionOver1of255(), 100 * d.fractionOver0p05(),
                           tol.describe() + baseNote, ok ? "pass" : "**FAIL**");
      if (!ok) {
        std::fprintf(stderr, "conformance: %s/%s outside tolerance: %s\n", c->name.c_str(),
                     name.c_str(), d.summary().c_str());
        // Attach the worst pixel's history: re-render the case with a recorder on that pixel.
        RasterOptions ro;
        ro.subpixelBits = subpixelBits;
        auto dev = createDevice(ro);
        PixelHistoryRecorder hist(int(d.worstX), int(d.worstY));
        rasterizerOf(*dev)->setPixelHistory(&hist);
        c->run(*dev);
        std::string text = hist.table();
        std::ofstream(img / (c->name + "-" + name + "-history.txt")) << text;
        histories += fmt::format(
            "### {} / {}: pixel ({}, {})\n\nTessera {}, Dawn {}\n\n```\n{}```\n\n", c->name, name,
            d.worstX, d.worstY,
            fmt::join(ours.pixel(d.worstX, d.worstY), ours.pixel(d.worstX, d.worstY) + 4, ", "),
            fmt::join(dawn.pixel(d.worstX, d.worstY), dawn.pixel(d.worstX, d.worstY) + 4, ", "),
            text);
      }
      if (updateGoldens && !goldenDir.empty()) {
        fs::path g = fs::path(goldenDir) / c->name;
        fs::create_directories(g);
        fs::copy_file(ddir / (name + ".bin"), g / (name + ".bin"),
                      fs::copy_options::overwrite_existing);
        std::ofstream(g / (name + ".json"))
            << nlohmann::json{{"format", r["format"]},
                              {"width", w},
                              {"height", h},
                              {"source", "Dawn " + std::string(manifest["adapter"])}}
                   .dump();
        // sRGB targets also as a PNG (the same bytes): the golden the public testing API reads.
        if (f == TextureFormat::RGBA8UnormSrgb) writeImage((g / (name + ".png")).string(), dawn);
      }
    }
    if (!c->freedom.empty()) freedoms += "- `" + c->name + "`: " + c->freedom + "\n";
  }
  std::printf("%s\n%d of %d targets within tolerance\n", table.c_str(), total - failures, total);
  if (!report.empty()) {
    std::ofstream md(report);
    md << "# Conformance against real WebGPU\n\n"
       << "Generated by `tools/conformance` (do not edit by hand). Every case is rendered by "
          "Tessera, captured as a trace "
          "(docs/trace-format.md), replayed on Dawn with the WGSL in `shading/wgsl/` (backend: "
       << backend
       << "), and every target is compared. Metrics are over RGBA in [0, 1] (rgba16float "
          "unclamped); "
          "depth targets compare the depth value.\n\n"
       << table << "\n"
       << (total - failures) << " of " << total << " targets within tolerance.\n\n"
       << "## Where the WebGPU spec leaves freedom\n\nThese cases have a tolerance above exact "
          "because the spec lets "
          "implementations differ there:\n\n"
       << freedoms
       << "- all cases: subpixel precision. WebGPU leaves it to the implementation; SwiftShader "
          "snaps vertices to "
          "4 bits (its Vulkan subPixelPrecisionBits), so this run used Tessera with "
          "--subpixel-bits "
       << subpixelBits << " (Tessera's default is 8).\n"
       << "\nWhole frames (the `workload` cases) must agree with Dawn on SwiftShader at least as "
          "well as Dawn on llvmpipe "
          "does on the same frame (the baseline column; replayed live); where llvmpipe cannot "
          "replay a frame (compatibility "
          "mode forbids textureLoad on depth textures) the bound is the one measured here on the "
          "guide's PBR workload at "
          "1920x1080: PSNR >= 46.7 dB with at most 0.028% of pixels over 0.05.\n";
    if (!histories.empty())
      md << "\n## Worst pixels of the cases outside tolerance\n\n" << histories;
  }
  // Refreshing goldens succeeds when every case replayed; the bounds apply to the live comparison.
  if (updateGoldens) return rc == 0 ? 0 : 1;
  return failures ? 1 : 0;
}
