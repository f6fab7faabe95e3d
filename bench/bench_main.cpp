// tessera-bench: the performance workloads rendered by Tessera and, from the same captured
// traces, by Dawn on SwiftShader and on llvmpipe (tools/dawn-replay --repeat), alternating
// between them; prints medians, min/max and ratios and writes docs/performance.md (+ SVG plots).
#include "cases.hpp"
#include "cli_util.hpp"
#include "core/image_compare.hpp"
#include "core/trace_recorder.hpp"
#include "raster/pixel_history.hpp"
#include "raster/rasterizer.hpp"
#include "scenes/demo_scenes.hpp"
#include "scenes/primitives.hpp"
#include "scenes/scene_renderer.hpp"
#include "shading/mipmaps.hpp"
#include "shading/shaders/post.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <sys/resource.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace tessera;
using Clock = std::chrono::steady_clock;

namespace {

double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

struct Stats {
  double median = NAN, min = NAN, max = NAN;
};
Stats stats(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The PBR spheres workload of the issue: 7x7 UV spheres (64x32 segments) + ground plane, the
// 3-texture material with mipmaps, depth32float, rgba16float target, then a tone-map pass.
Scene pbrWorkload() {
  Scene s = demoSpheresScene(64, 32);
  s.settings.effects = Effects{};
  s.settings.effects.tonemap = true;
  return s;
}
// The SSAO frame: G-buffer (normals + depth32float), SSAO 16 samples, 4x4 blur, lighting, composite.
Scene ssaoWorkload() {
  Scene s = pbrWorkload();
  s.settings.effects.ssao = true;
  s.settings.ssao.samples = 16;
  s.settings.ssao.blurRadius = 2;
  return s;
}

// What a frame must hold at least: its render targets and the scene's data (buffers, textures).
struct Footprint {
  uint64_t targetBytes = 0, sceneBytes = 0;
};

uint64_t textureBytes(Texture& t) {
  uint64_t n = 0;
  for (uint32_t l = 0; l < t.mipLevelCount(); ++l)
    for (uint32_t a = 0; a < t.depthOrArrayLayers(); ++a) n += t.subresource(l, a).size();
  return n;
}

// Every distinct buffer and texture the scene's draws bind.
uint64_t sceneBytes(const GpuScene& g) {
  std::set<const void*> seen;
  uint64_t n = 0;
  auto buffer = [&](const std::shared_ptr<Buffer>& b) {
    if (b && seen.insert(b.get()).second) n += b->size();
  };
  buffer(g.frameUniforms);
  for (const GpuDraw& d : g.draws) {
    buffer(d.vertexBuffer), buffer(d.indexBuffer);
    for (const auto& group : {d.material, d.object})
      for (const BindGroupEntry& e : group->entries()) {
        buffer(e.buffer);
        if (e.textureView && seen.insert(&e.textureView->texture()).second)
          n += textureBytes(const_cast<Texture&>(e.textureView->texture()));
      }
  }
  return n;
}

struct Workload {
  std::string name, description;
  std::function<void(Device&)> frame; // one frame (after setup)
  std::function<void(Device&)> setup;
  std::function<std::shared_ptr<Texture>()>
      output;                           // the frame's final image (compared with Dawn's)
  std::function<Footprint()> footprint; // after a frame
  // Wall time of each pass of the last frame (scene workloads; empty for a single pass).
  std::function<std::vector<std::pair<std::string, double>>()> passTimes = [] {
    return std::vector<std::pair<std::string, double>>{};
  };
  // The fragment work of each pass of the last frame, in passTimes' order (scene workloads).
  std::function<std::vector<FragmentWork>()> passWork = [] { return std::vector<FragmentWork>{}; };
};

struct SceneRun {
  std::unique_ptr<SceneRenderer> renderer;
  GpuScene gpu;
  FrameSettings settings;
  std::shared_ptr<Texture> last;
  uint64_t transientBytes = 0;
  std::vector<std::pair<std::string, double>> passTimes;
  std::vector<FragmentWork> passWork;
};

// Renders a scene workload: setup uploads, frame renders the graph once.
void sceneWorkload(Workload& w, std::shared_ptr<SceneRun> run, Scene scene, uint32_t width,
                   uint32_t height) {
  auto sc = std::make_shared<Scene>(std::move(scene));
  w.setup = [run, sc, width, height](Device& d) {
    run->renderer = std::make_unique<SceneRenderer>(d);
    run->settings = sc->settings;
    run->settings.width = width, run->settings.height = height;
    run->settings.outputFormat = TextureFormat::RGBA8Unorm;
    run->gpu = run->renderer->upload(*sc, run->settings);
  };
  w.frame = [run](Device&) {
    // The previous frame is let go first, as a render loop presents a frame and drops it: the
    // renderer then reuses its output texture, as Dawn's side renders into one target.
    run->last.reset();
    FrameOutput out = run->renderer->render(run->gpu, run->settings);
    run->last = out.color, run->transientBytes = out.peakTransientBytes,
    run->passTimes = out.passTimesMs, run->passWork = out.passWork;
  };
  w.passTimes = [run] { return run->passTimes; };
  w.passWork = [run] { return run->passWork; };
  w.output = [run] { return run->last; };
  w.footprint = [run] {
    return Footprint{run->transientBytes + textureBytes(*run->last), sceneBytes(run->gpu)};
  };
}

// A full-screen pass sampling a 1080p rgba8unorm-srgb texture into rgba8unorm.
struct FullscreenRun {
  std::shared_ptr<RenderPipeline> pipeline;
  std::shared_ptr<BindGroup> group;
  std::shared_ptr<Texture> source, target;
};
void fullscreenWorkload(Workload& w, std::shared_ptr<FullscreenRun> run, uint32_t W, uint32_t H) {
  w.setup = [run, W, H](Device& d) {
    std::vector<uint8_t> px(size_t(W) * H * 4);
    for (uint32_t y = 0; y < H; ++y)
      for (uint32_t x = 0; x < W; ++x) {
        uint8_t* p = &px[(size_t(y) * W + x) * 4];
        p[0] = uint8_t(x * 255 / W), p[1] = uint8_t(y * 255 / H), p[2] = uint8_t((x ^ y) & 255),
        p[3] = 255;
      }
    auto tex = createTextureWithMips(d, "1080p source", px.data(), W, H, true, false);
    run->source = tex;
    auto module = d.createShaderModule(shaders::fullscreenShaderModule());
    RenderPipelineDescriptor pd;
    pd.label = "fullscreen sample";
    pd.vertex.module = module;
    pd.vertex.entryPoint = "vs_fullscreen";
    pd.fragment = FragmentState{module, "fs_blit", {{TextureFormat::RGBA8Unorm}}};
    run->pipeline = d.createRenderPipeline(pd);
    SamplerDescriptor sd;
    sd.magFilter = sd.minFilter = FilterMode::Linear;
    BindGroupEntry te, se;
    te.binding = 0, te.textureView = tex->createView();
    se.binding = 1, se.sampler = d.createSampler(sd);
    run->group = d.createBindGroup({"fullscreen", run->pipeline->getBindGroupLayout(0), {te, se}});
    TextureDescriptor td;
    td.label = "output";
    td.size = {W, H, 1};
    td.format = TextureFormat::RGBA8Unorm;
    td.usage = TextureUsage::RenderAttachment | TextureUsage::CopySrc;
    run->target = d.createTexture(td);
  };
  w.frame = [run](Device& d) {
    auto enc = d.createCommandEncoder({"fullscreen"});
    RenderPassColorAttachment ca;
    ca.view = run->target->createView();
    ca.loadOp = LoadOp::Clear, ca.storeOp = StoreOp::Store;
    auto pass = enc->beginRenderPass({"fullscreen", {ca}, {}});
    pass->setPipeline(run->pipeline);
    pass->setBindGroup(0, run->group);
    pass->draw(3);
    pass->end();
    d.queue().submit({enc->finish()});
  };
  w.output = [run] { return run->target; };
  w.footprint = [run] { return Footprint{textureBytes(*run->target), textureBytes(*run->source)}; };
}

struct Measured {
  std::string name, description;
  Stats tessera, swiftshader, llvmpipe;
  std::string agreement; // Tessera's output vs each Dawn backend's, under the conformance bound
  bool agrees = true;
  std::string swiftshaderFailure, llvmpipeFailure; // Dawn's message where a backend did not render
  std::vector<std::pair<std::string, FragmentWork>> work; // per pass of one frame
};

// Tessera's output against the readback the replay wrote for a backend.
std::string agreementWith(const Texture& ours, const fs::path& readback, bool& agrees) {
  if (!fs::exists(readback)) {
    agrees = false;
    return "no output";
  }
  Image dawn = conformance::decodeRaw(slurp(readback), ours.format(), ours.width(), ours.height());
  ImageDiff d = compareImages(readTexture(ours), dawn);
  bool ok = conformance::wholeFrameTolerance().accepts(d);
  agrees &= ok;
  return fmt::format("{:.1f} dB, {:.3f}% > 0.05{}", d.psnr, 100.0 * d.fractionOver0p05(),
                     ok ? "" : " **outside**");
}

// Dawn's timings of a trace on one backend; empty Stats and Dawn's own message in failure when
// the replay fails (the report quotes it, so an n/a says why).
Stats dawnTimes(const std::string& replay, const std::string& backend, const fs::path& trace,
                const fs::path& out, int frames, const std::string& wgsl, std::string& failure) {
  const fs::path log = out / (trace.stem().string() + ".stderr");
  fs::create_directories(out);
  std::string cmd =
      fmt::format("{} --backend {} --wgsl '{}' --out '{}' --repeat {} '{}' > /dev/null 2> '{}'",
                  replay, backend, wgsl, out.string(), frames, trace.string(), log.string());
  if (std::system(cmd.c_str()) != 0) {
    // The replay reports a failed trace as "dawn-replay: TRACE: message", then Dawn's context
    // lines (" - While ..."): the message is kept. Failing before any trace (a backend that is
    // not installed), it says "dawn-replay: message": that is kept where no trace's is.
    std::istringstream lines(fs::exists(log) ? slurp(log) : "");
    const std::string tool = "dawn-replay: ", prefix = tool + trace.string() + ": ";
    failure = "the replay failed";
    bool traceMessage = false;
    for (std::string line; std::getline(lines, line);)
      if (line.rfind(prefix, 0) == 0)
        failure = line.substr(prefix.size()), traceMessage = true;
      else if (!traceMessage && line.rfind(tool, 0) == 0)
        failure = line.substr(tool.size());
    return {};
  }
  auto j = nlohmann::json::parse(slurp(out / trace.stem() / "timing.json"));
  std::vector<double> v = j["ms"].get<std::vector<double>>();
  if (v.size() > 1) v.erase(v.begin()); // the first repeat warms up
  return stats(v);
}

std::string fmtMs(const Stats& s) {
  if (std::isnan(s.median)) return "n/a";
  return fmt::format("{:.1f} ({:.1f}–{:.1f})", s.median, s.min, s.max);
}
std::string ratio(const Stats& peer, const Stats& us) {
  if (std::isnan(peer.median) || std::isnan(us.median)) return "n/a";
  return fmt::format("{:.2f}x", peer.median / us.median);
}

// Why a peer shows n/a, in Dawn's words, and, where Dawn blames compatibility mode, what that is.
std::string peerFailures(const std::vector<Measured>& results) {
  std::string r, compat;
  for (const Measured& m : results) {
    for (const auto& [peer, why] : {std::pair{"SwiftShader", &m.swiftshaderFailure},
                                    std::pair{"llvmpipe", &m.llvmpipeFailure}})
      if (!why->empty())
        r += fmt::format("- {} on Dawn + {}: n/a, Dawn said: `{}`\n", m.name, peer, *why);
    if (m.llvmpipeFailure.find("compatibility mode") != std::string::npos)
      compat += (compat.empty() ? "" : ", ") + m.name;
  }
  if (r.empty()) return r;
  r = "\nWhere a peer could not render a workload (its n/a above):\n\n" + r;
  if (!compat.empty())
    r += "\nDawn reaches llvmpipe only through its OpenGL ES backend, which it offers at the "
         "`compatibility` feature level alone; that level forbids textureLoad on depth textures "
         "and non-comparison samplers on them, which the screen-space passes use as the guide "
         "writes them, so " +
         compat + " has no llvmpipe time.\n";
  return r;
}

// A horizontal bar chart (log scale) as SVG: one group of bars per workload.
void writeSvg(const fs::path& path, const std::vector<Measured>& m) {
  const int rowH = 22, left = 190, width = 760;
  double maxV = 1;
  for (auto& x : m)
    for (const Stats* s : {&x.tessera, &x.swiftshader, &x.llvmpipe})
      if (!std::isnan(s->median)) maxV = std::max(maxV, s->median);
  double lmax = std::log10(maxV * 2), lmin = -1;
  auto xOf = [&](double v) {
    return left + (std::log10(std::max(v, 0.1)) - lmin) / (lmax - lmin) * (width - left - 20);
  };
  int h = int(m.size()) * rowH * 4 + 40;
  std::ofstream o(path);
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << h
    << "' font-family='sans-serif' font-size='11'>\n";
  o << "<rect width='100%' height='100%' fill='white'/>\n";
  const char* colors[3] = {"#2b7bba", "#e08a2c", "#5a9e4b"};
  const char* names[3] = {"Tessera", "Dawn + SwiftShader", "Dawn + llvmpipe"};
  int y = 20;
  for (auto& x : m) {
    o << "<text x='4' y='" << y + 14 << "' font-weight='bold'>" << x.name << "</text>\n";
    const Stats* s[3] = {&x.tessera, &x.swiftshader, &x.llvmpipe};
    for (int i = 0; i < 3; ++i) {
      int yy = y + rowH * (i + 1) - 4;
      if (!std::isnan(s[i]->median)) {
        o << "<rect x='" << left << "' y='" << yy << "' width='" << xOf(s[i]->median) - left
          << "' height='" << rowH - 6 << "' fill='" << colors[i] << "'/>\n";
        o << "<text x='" << xOf(s[i]->median) + 4 << "' y='" << yy + 12 << "'>"
          << fmt::format("{:.1f} ms", s[i]->median) << "</text>\n";
      }
      o << "<text x='20' y='" << yy + 12 << "'>" << names[i] << "</text>\n";
    }
    y += rowH * 4;
  }
  o << "<text x='" << left << "' y='" << h - 6 << "'>median frame time, log scale</text>\n</svg>\n";
}

void writeLineSvg(const fs::path& path, const std::string& title,
                  const std::vector<std::pair<double, double>>& pts, const std::string& xLabel) {
  const int W = 520, H = 300, l = 60, b = 40;
  double mx = 0, my = 0;
  for (auto& p : pts) mx = std::max(mx, p.first), my = std::max(my, p.second);
  auto X = [&](double v) { return l + v / mx * (W - l - 20); };
  auto Y = [&](double v) { return H - b - v / my * (H - b - 30); };
  std::ofstream o(path);
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='11'>\n"
    << "<rect width='100%' height='100%' fill='white'/>\n<text x='" << l
    << "' y='16' font-weight='bold'>" << title << "</text>\n"
    << "<line x1='" << l << "' y1='" << H - b << "' x2='" << W - 20 << "' y2='" << H - b
    << "' stroke='black'/>\n"
    << "<line x1='" << l << "' y1='" << H - b << "' x2='" << l << "' y2='30' stroke='black'/>\n"
    << "<text x='" << (W / 2) << "' y='" << H - 8 << "'>" << xLabel
    << "</text>\n<text x='4' y='30'>ms</text>\n<polyline fill='none' stroke='#2b7bba' "
       "stroke-width='2' points='";
  for (auto& p : pts) o << X(p.first) << "," << Y(p.second) << " ";
  o << "'/>\n";
  for (auto& p : pts)
    o << "<circle cx='" << X(p.first) << "' cy='" << Y(p.second)
      << "' r='3' fill='#2b7bba'/><text x='" << X(p.first) + 4 << "' y='" << Y(p.second) - 4 << "'>"
      << fmt::format("{:.0f}", p.second) << "</text>\n";
  o << "</svg>\n";
}

long peakRssKiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// One warm-up frame, then the median of three (the effect-cost and scaling tables).
double medianFrameMs(SceneRenderer& r, const GpuScene& gpu, const FrameSettings& fs) {
  r.render(gpu, fs);
  std::vector<double> v;
  for (int i = 0; i < 3; ++i) {
    auto a = Clock::now();
    r.render(gpu, fs);
    v.push_back(ms(a, Clock::now()));
  }
  return stats(v).median;
}

// A scene uploaded to a device of its own with the given thread count (0: every core), warmed
// up by one frame; frameMs times one more frame.
struct SceneTimer {
  std::unique_ptr<Device> device;
  std::unique_ptr<SceneRenderer> renderer;
  GpuScene gpu;
  FrameSettings fs;
  SceneTimer(const Scene& s, uint32_t w, uint32_t h, uint32_t threads) {
    RasterOptions ro;
    ro.threads = threads;
    device = createDevice(ro);
    renderer = std::make_unique<SceneRenderer>(*device);
    fs = s.settings;
    fs.width = w, fs.height = h;
    gpu = renderer->upload(s, fs);
    renderer->render(gpu, fs);
  }
  double frameMs() {
    auto a = Clock::now();
    renderer->render(gpu, fs);
    return ms(a, Clock::now());
  }
};

const std::vector<std::string> kWorkloads = {"fullscreen-1080p", "pbr-spheres", "ssao-frame"};

Workload makeWorkload(const std::string& name, uint32_t W, uint32_t H) {
  if (name == "fullscreen-1080p") {
    Workload w{name, "full-screen pass sampling a 1080p rgba8unorm-srgb texture into rgba8unorm"};
    fullscreenWorkload(w, std::make_shared<FullscreenRun>(), W, H);
    return w;
  }
  if (name == "pbr-spheres") {
    Workload w{name, "7x7 UV spheres (64x32) + ground, 3-texture PBR with mipmaps, depth32float, "
                     "rgba16float, tone map"};
    sceneWorkload(w, std::make_shared<SceneRun>(), pbrWorkload(), W, H);
    return w;
  }
  if (name == "ssao-frame") {
    Workload w{
        name,
        "G-buffer (normals + depth32float), SSAO 16 samples, 4x4 blur, PBR lighting, tone map"};
    sceneWorkload(w, std::make_shared<SceneRun>(), ssaoWorkload(), W, H);
    return w;
  }
  throw std::invalid_argument("unknown workload " + name);
}

// Resident set size now (KiB), from /proc/self/statm.
long currentRssKiB() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

// Memory of one workload in a fresh process (tessera-bench --memory-of NAME): what the process
// grew by from before the device existed to its peak over setup and two frames, next to what
// the frame must hold.
struct MemoryResult {
  std::string name;
  double peakMiB = NAN, targetsMiB = NAN, sceneMiB = NAN;
};
int reportMemory(const std::string& name, uint32_t W, uint32_t H) {
  long base = currentRssKiB();
  auto device = createDevice();
  Workload w = makeWorkload(name, W, H);
  w.setup(*device);
  w.frame(*device);
  w.frame(*device);
  Footprint fp = w.footprint();
  nlohmann::json j = {{"peakKiB", peakRssKiB() - base},
                      {"targetBytes", fp.targetBytes},
                      {"sceneBytes", fp.sceneBytes}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}
MemoryResult measureMemory(const std::string& self, const std::string& name) {
  MemoryResult r{name};
  std::string cmd = fmt::format("'{}' --memory-of {}", self, name);
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  if (pclose(p) != 0) return r;
  auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) return r;
  r.peakMiB = j["peakKiB"].get<double>() / 1024.0;
  r.targetsMiB = j["targetBytes"].get<double>() / (1024.0 * 1024.0);
  r.sceneMiB = j["sceneBytes"].get<double>() / (1024.0 * 1024.0);
  return r;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Tessera's performance workloads, side by side with Dawn on CPU backends",
               "tessera-bench"};
  std::string out = "build/bench", replay, wgsl = "shading/wgsl", report;
  int frames = 5;
  bool skipDawn = false, scaling = true;
  std::string only; // profiling aid: time one workload, nothing else
  uint32_t W = 1920, H = 1080;
  app.add_option("--out", out)->capture_default_str();
  app.add_option("--replay", replay, "Command that runs the Dawn replay (node .../replay.mjs)");
  app.add_option("--wgsl", wgsl)->capture_default_str();
  app.add_option("--report", report, "Markdown report to write (docs/performance.md)");
  app.add_option("--frames", frames, "Timed frames per backend (after one warm-up)")
      ->capture_default_str();
  app.add_flag("--no-dawn", skipDawn, "Time Tessera only");
  app.add_flag("!--no-scaling", scaling, "Skip the scaling curves");
  app.add_option("--only", only,
                 "Time only this workload (fullscreen-1080p, pbr-spheres, ssao-frame); no report");
  std::string memoryOf;
  app.add_option("--memory-of", memoryOf,
                 "Internal: run one workload in this process and print its memory as JSON");
  // Profiling aid: the --only workload at another size, e.g. 256x256, where its textures stay in
  // cache (the report's workloads are 1920x1080 by definition, so it needs --only).
  std::string size;
  app.add_option("--size", size, "With --only: frame size WxH instead of 1920x1080");
  // Off by default so that A/B runs of --only stay untimed (the timing costs about 1%).
  bool stages = false;
  app.add_flag("--stages", stages,
               "With --only: split the tiles' time into rasterization, shading and merge");
  CLI11_PARSE(app, argc, argv);
  if (!size.empty()) {
    try {
      if (only.empty())
        throw cli::UsageError("--size needs --only, e.g. --only pbr-spheres --size 1280x720");
      cli::parseSize(size, W, H);
    } catch (const cli::UsageError& e) {
      std::fprintf(stderr, "tessera-bench: %s\n", e.what());
      return 2;
    }
  }
  if (!memoryOf.empty()) return reportMemory(memoryOf, W, H);
  fs::create_directories(out);

  std::vector<Measured> results;
  auto bench = [&](Workload w) {
    if (!only.empty() && w.name != only) return;
    // Tessera: setup (with capture), warm-up, timed frames.
    auto device = createDevice();
    if (stages && !only.empty()) rasterizerOf(*device)->setStageTiming(true);
    TraceRecorder rec;
    device->setRecorder(&rec);
    w.setup(*device);
    w.frame(*device);
    rec.readback(*w.output(), "output");
    device->setRecorder(nullptr);
    std::vector<double> t;
    std::map<std::string, std::vector<double>> perPass; // --only prints each pass's median
    rasterizerOf(*device)->stats().reset();
    for (int i = 0; i < frames; ++i) {
      auto a = Clock::now();
      w.frame(*device);
      t.push_back(ms(a, Clock::now()));
      for (const auto& [pass, pms] : w.passTimes()) perPass[pass].push_back(pms);
    }
    if (!only.empty()) {
      for (auto& [pass, times] : perPass)
        std::fprintf(stderr, "  pass %-20s %s ms\n", pass.c_str(), fmtMs(stats(times)).c_str());
      // Stage times are summed over the frames: print their mean per frame.
      const RasterStats& st = rasterizerOf(*device)->stats();
      const double f = frames;
      std::fprintf(stderr,
                   "  stages per frame: vertex %.2f, clip/setup %.2f, binning %.2f, "
                   "raster+shade+merge %.2f ms\n",
                   st.vertexMs / f, st.setupMs / f, st.binMs / f, st.rasterMs / f);
      if (stages)
        std::fprintf(stderr,
                     "  of which: rasterization %.2f, fragment shading %.2f, output merge %.2f "
                     "ms\n",
                     st.coverageMs / f, st.shadeMs / f, st.mergeMs / f);
    }
    Measured m{w.name, w.description, stats(t), {}, {}, ""};
    // Every frame does the same work: the last frame's passes, or the one pass's share of the
    // stats (the full-screen workload is one pass outside the frame graph).
    const auto passTimes = w.passTimes();
    const auto passWork = w.passWork();
    for (size_t i = 0; i < passWork.size() && i < passTimes.size(); ++i)
      m.work.push_back({passTimes[i].first, passWork[i]});
    if (m.work.empty() && frames > 0) {
      FragmentWork fw = rasterizerOf(*device)->stats().fragments;
      fw.batches /= frames, fw.quads /= frames, fw.coveredLanes /= frames,
          fw.samplesWritten /= frames, fw.packedBatches /= frames, fw.blocks /= frames;
      m.work.push_back({"full-screen pass", fw});
    }
    if (!only.empty())
      for (const auto& [pass, fw] : m.work)
        std::fprintf(stderr,
                     "  work %-20s %llu batches, %llu quads, %.1f%% helper lanes, %llu packed, "
                     "%llu blocks\n",
                     pass.c_str(), (unsigned long long)fw.batches, (unsigned long long)fw.quads,
                     100.0 * fw.helperShare(), (unsigned long long)fw.packedBatches,
                     (unsigned long long)fw.blocks);
    fs::path trace = fs::path(out) / "traces" / w.name;
    fs::create_directories(trace.parent_path());
    if (!replay.empty() && !skipDawn) {
      rec.write(trace.string());
      m.swiftshader =
          dawnTimes(replay, "swiftshader", trace.string() + ".json", fs::path(out) / "swiftshader",
                    frames + 1, wgsl, m.swiftshaderFailure);
      m.llvmpipe = dawnTimes(replay, "llvmpipe", trace.string() + ".json",
                             fs::path(out) / "llvmpipe", frames + 1, wgsl, m.llvmpipeFailure);
      // The same frame, so the same image within the conformance bound: nobody wins by skipping work.
      m.agreement = "SwiftShader " +
                    agreementWith(*w.output(),
                                  fs::path(out) / "swiftshader" / w.name / "output.bin", m.agrees);
      if (!std::isnan(m.llvmpipe.median))
        m.agreement += "; llvmpipe " +
                       agreementWith(*w.output(),
                                     fs::path(out) / "llvmpipe" / w.name / "output.bin", m.agrees);
      // Alternate: Tessera again after the peers, so a noisy neighbour affects both.
      for (int i = 0; i < frames; ++i) {
        auto a = Clock::now();
        w.frame(*device);
        t.push_back(ms(a, Clock::now()));
      }
      m.tessera = stats(t);
    }
    std::fprintf(stderr, "%-22s tessera %s ms | swiftshader %s | llvmpipe %s | %s\n",
                 w.name.c_str(), fmtMs(m.tessera).c_str(), fmtMs(m.swiftshader).c_str(),
                 fmtMs(m.llvmpipe).c_str(), m.agreement.c_str());
    results.push_back(m);
  };

  for (const std::string& name : kWorkloads) bench(makeWorkload(name, W, H));
  if (!only.empty()) return 0;
  // First frame of the PBR workload, pipeline creation included: a fresh device each time.
  std::vector<double> first;
  for (int i = 0; i < frames; ++i) {
    auto a = Clock::now();
    auto device = createDevice();
    SceneRenderer r(*device);
    Scene s = pbrWorkload();
    FrameSettings fs = s.settings;
    fs.width = W, fs.height = H;
    r.render(r.upload(s, fs), fs);
    first.push_back(ms(a, Clock::now()));
  }
  // Tiny in-process render: 64x64, new device and pipeline, one draw, readback.
  std::vector<double> tiny;
  for (int i = 0; i < 50; ++i) {
    auto a = Clock::now();
    auto device = createDevice();
    auto module = device->createShaderModule(shaders::fullscreenShaderModule());
    RenderPipelineDescriptor pd;
    pd.vertex.module = module;
    pd.vertex.entryPoint = "vs_fullscreen";
    pd.fragment = FragmentState{module, "fs_blit", {{TextureFormat::RGBA8Unorm}}};
    auto pipeline = device->createRenderPipeline(pd);
    uint8_t px[16] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
    auto tex = createTextureWithMips(*device, "tiny", px, 2, 2, false, false);
    BindGroupEntry te, se;
    te.binding = 0, te.textureView = tex->createView();
    se.binding = 1, se.sampler = device->createSampler();
    auto group = device->createBindGroup({"tiny", pipeline->getBindGroupLayout(0), {te, se}});
    TextureDescriptor td;
    td.size = {64, 64, 1};
    td.format = TextureFormat::RGBA8Unorm;
    td.usage = TextureUsage::RenderAttachment | TextureUsage::CopySrc;
    auto target = device->createTexture(td);
    auto buf = device->createBuffer({"rb", 256 * 64, BufferUsage::CopyDst | BufferUsage::MapRead});
    auto enc = device->createCommandEncoder();
    RenderPassColorAttachment ca;
    ca.view = target->createView();
    ca.loadOp = LoadOp::Clear, ca.storeOp = StoreOp::Store;
    auto pass = enc->beginRenderPass({"tiny", {ca}, {}});
    pass->setPipeline(pipeline);
    pass->setBindGroup(0, group);
    pass->draw(3);
    pass->end();
    enc->copyTextureToBuffer({target}, {buf, 0, 256, 64}, {64, 64, 1});
    device->queue().submit({enc->finish()});
    buf->mapAsync(MapMode::Read);
    volatile auto b0 = buf->getMappedRange()[0];
    (void)b0;
    tiny.push_back(ms(a, Clock::now()));
  }

  // What each effect costs, and what asking for pixel history costs (Tessera, 1080p PBR scene).
  std::vector<std::pair<std::string, double>> effectCosts;
  auto timeEffects = [&](const std::string& effects, bool history) {
    auto device = createDevice();
    SceneRenderer r(*device);
    Scene s = pbrWorkload();
    FrameSettings fs = s.settings;
    fs.width = W, fs.height = H;
    fs.effects = parseEffects(effects);
    auto gpu = r.upload(s, fs);
    PixelHistoryRecorder hist(int(W / 2), int(H / 2));
    if (history) rasterizerOf(*device)->setPixelHistory(&hist);
    return medianFrameMs(r, gpu, fs);
  };
  if (scaling) {
    for (const char* e : {"none", "tonemap", "bloom,tonemap", "tonemap,grade,fxaa", "ssao,tonemap",
                          "ssr,tonemap", "ssao,ssr,bloom,tonemap,grade,fxaa"})
      effectCosts.push_back({e, timeEffects(e, false)});
    effectCosts.push_back({"tonemap + pixel history of one pixel", timeEffects("tonemap", true)});
  }

  // Scaling curves (Tessera): resolution, triangle count, threads.
  std::vector<std::pair<double, double>> byPixels, byTriangles;
  // Per frame workload: its median frame on 1 thread and on 2.
  struct ThreadScaling {
    std::string name;
    double oneMs, twoMs;
  };
  std::vector<ThreadScaling> byThreads;
  auto timeScene = [&](Scene s, uint32_t w, uint32_t h, uint32_t threads) {
    SceneTimer t(s, w, h, threads);
    std::vector<double> v;
    for (int i = 0; i < 3; ++i) v.push_back(t.frameMs());
    return stats(v).median;
  };
  if (scaling) {
    for (auto [w, h] : {std::pair<uint32_t, uint32_t>{1280, 720}, {1920, 1080}, {3840, 2160}})
      byPixels.push_back({double(w) * h / 1e6, timeScene(pbrWorkload(), w, h, 0)});
    for (uint32_t seg : {16u, 48u, 96u, 160u, 320u}) { // ~10k .. ~2M triangles
      Scene s = demoSpheresScene(seg, seg / 2);
      s.settings.effects = Effects{};
      double tris = 49.0 * seg * (seg / 2) * 2 + 2;
      byTriangles.push_back({tris / 1e6, timeScene(s, 960, 540, 0)});
    }
    for (const std::string& name : kWorkloads) {
      // 1 and 2 threads alternate frame by frame (7 each, medians), so a noisy neighbour slows
      // both alike; timed one after the other, one busy moment decided the ratio.
      std::unique_ptr<Device> devices[2];
      Workload runs[2];
      for (int k = 0; k < 2; ++k) {
        RasterOptions ro;
        ro.threads = uint32_t(k + 1);
        devices[k] = createDevice(ro);
        runs[k] = makeWorkload(name, W, H);
        runs[k].setup(*devices[k]);
        runs[k].frame(*devices[k]); // warm-up
      }
      std::vector<double> times[2];
      for (int i = 0; i < 7; ++i)
        for (int k = 0; k < 2; ++k) {
          auto a = Clock::now();
          runs[k].frame(*devices[k]);
          times[k].push_back(ms(a, Clock::now()));
        }
      byThreads.push_back({name, stats(times[0]).median, stats(times[1]).median});
    }
    writeLineSvg(fs::path(out) / "scaling-pixels.svg", "PBR spheres: time vs pixels (Tessera)",
                 byPixels, "megapixels");
    writeLineSvg(fs::path(out) / "scaling-triangles.svg",
                 "Spheres at 960x540: time vs triangles (Tessera)", byTriangles,
                 "million triangles");
  }
  writeSvg(fs::path(out) / "workloads.svg", results);
  std::vector<MemoryResult> memory;
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  for (const std::string& name : kWorkloads) memory.push_back(measureMemory(self, name));

  std::string table = "| workload | Tessera ms | Dawn + SwiftShader ms | Dawn + llvmpipe ms | "
                      "SwiftShader / Tessera | llvmpipe / Tessera "
                      "| output vs Dawn (PSNR, pixels > 0.05) |\n|---|---|---|---|---|---|---|\n";
  for (auto& m : results)
    table += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", m.name, fmtMs(m.tessera),
                         fmtMs(m.swiftshader), fmtMs(m.llvmpipe), ratio(m.swiftshader, m.tessera),
                         ratio(m.llvmpipe, m.tessera), m.agreement.empty() ? "-" : m.agreement);
  std::string memTable = "| workload | peak memory (MiB) | render targets (MiB) | scene data (MiB) "
                         "| peak / (targets + scene) |\n"
                         "|---|---|---|---|---|\n";
  for (auto& m : memory)
    memTable += fmt::format("| {} | {:.1f} | {:.1f} | {:.1f} | {:.2f} |\n", m.name, m.peakMiB,
                            m.targetsMiB, m.sceneMiB, m.peakMiB / (m.targetsMiB + m.sceneMiB));
  // Against the targets, stated plainly.
  auto verdict = [](bool met) { return met ? "met" : "**not met**"; };
  // A speed ratio is met when even Tessera's slowest frame against the peer's fastest reaches
  // it; met on the medians alone it is borderline: on this shared machine the same code's
  // ratios vary by about 10% from run to run.
  auto ratioVerdict = [](const Stats& peer, const Stats& own, double target) {
    if (peer.median / own.median < target) return "**not met**";
    return peer.min / own.max >= target ? "met"
                                        : "borderline (met on medians, not on the slowest frame)";
  };
  std::string targets = "| target | measured (medians; fastest peer frame / slowest Tessera frame) "
                        "| |\n|---|---|---|\n";
  for (auto& m : results) {
    double rs = m.swiftshader.median / m.tessera.median, rl = m.llvmpipe.median / m.tessera.median;
    if (!std::isnan(rs))
      targets += fmt::format(
          "| {}: >= 10x faster than Dawn + SwiftShader | {:.2f}x ({:.2f}x) | {} |\n", m.name, rs,
          m.swiftshader.min / m.tessera.max, ratioVerdict(m.swiftshader, m.tessera, 10));
    if (!std::isnan(rl))
      targets += fmt::format("| {}: >= 3x faster than Dawn + llvmpipe | {:.2f}x ({:.2f}x) | {} |\n",
                             m.name, rl, m.llvmpipe.min / m.tessera.max,
                             ratioVerdict(m.llvmpipe, m.tessera, 3));
    if (!m.agreement.empty())
      targets += fmt::format("| {}: output within the conformance bound | {} | {} |\n", m.name,
                             m.agreement, verdict(m.agrees));
  }
  Stats f = stats(first), ti = stats(tiny);
  targets += fmt::format("| tiny render under 1 ms in-process | {} ms | {} |\n", fmtMs(ti),
                         verdict(ti.median < 1.0));
  for (const ThreadScaling& t : byThreads) {
    const double sp = t.oneMs / t.twoMs;
    targets += fmt::format("| {}: 2 threads >= 1.8x faster than 1 | {:.2f}x | {} |\n", t.name, sp,
                           verdict(sp >= 1.8));
  }
  for (auto& m : memory) {
    double r = m.peakMiB / (m.targetsMiB + m.sceneMiB);
    targets +=
        fmt::format("| {}: peak memory <= 2 x (render targets + scene data) | {:.2f}x | {} |\n",
                    m.name, r, verdict(r <= 2.0));
  }
  // Linearity: the marginal cost per unit between successive points of each curve.
  auto marginal = [](const std::vector<std::pair<double, double>>& c) {
    std::string r;
    for (size_t i = 1; i < c.size(); ++i)
      r += fmt::format("{}{:.1f}", i > 1 ? ", " : "",
                       (c[i].second - c[i - 1].second) / (c[i].first - c[i - 1].first));
    return r;
  };
  std::printf("%s\nfirst frame (pipelines included): %s ms\ntiny 64x64 render in-process: %s "
              "ms\npeak RSS %ld MiB\n",
              table.c_str(), fmtMs(f).c_str(), fmtMs(ti).c_str(), peakRssKiB() / 1024);
  if (!report.empty()) {
    std::ofstream md(report);
    md << "# Performance\n\nGenerated by `tools/bench` (do not edit by hand) on this machine: "
       << std::thread::hardware_concurrency() << " hardware threads, SIMD path `" << simdIsaName()
       << "`. 1920x1080, median of " << frames
       << " frames after a warm-up (min–max in brackets), each frame submitted and awaited; Dawn "
          "replays the traces Tessera "
          "captured, with the same WGSL, so both render the same frame.\n\n"
       << table << peerFailures(results) << "\n![workloads](performance/workloads.svg)\n\n"
       << "The output column compares Tessera's final image with each Dawn backend's readback of "
          "the same frame under the "
          "conformance suite's whole-frame bound (PSNR >= 46.7 dB, <= 0.028% of pixels off by more "
          "than 0.05), so no "
          "backend is timed on less work than the others.\n\n"
       << fmt::format(
              "- First frame of the PBR workload with device and pipeline creation: {} ms\n",
              fmtMs(f))
       << fmt::format("- Tiny render (64x64, new device + pipeline, one draw, readback, "
                      "in-process): {} ms\n",
                      fmtMs(ti));
    if (scaling) {
      md << "\n## What each effect costs\n\nThe PBR workload at 1920x1080 with each effect list "
            "(the graph contains only the passes "
            "the list asks for; `none` is one forward pass writing the output):\n\n| effects | ms "
            "|\n|---|---|\n";
      for (auto& [e, t] : effectCosts) md << fmt::format("| {} | {:.1f} |\n", e, t);
      md << "\nWithout a pixel-history recorder the rasterizer pays one pointer test per covered "
            "pixel; with one, tiles run "
            "on one thread (events then come in primitive order), which is what the last row "
            "measures.\n";
      md << "\n## Scaling\n\n| megapixels | ms |\n|---|---|\n";
      for (auto& p : byPixels) md << fmt::format("| {:.2f} | {:.1f} |\n", p.first, p.second);
      md << "\n| million triangles | ms |\n|---|---|\n";
      for (auto& p : byTriangles) md << fmt::format("| {:.3f} | {:.1f} |\n", p.first, p.second);
      md << "\n| workload (1080p) | 1 thread ms | 2 threads ms | 2 threads vs 1 |\n"
            "|---|---|---|---|\n";
      for (const ThreadScaling& t : byThreads)
        md << fmt::format("| {} | {:.1f} | {:.1f} | {:.2f}x |\n", t.name, t.oneMs, t.twoMs,
                          t.oneMs / t.twoMs);
      md << "\n1 and 2 threads alternate frame by frame, 7 frames each (medians), so a busy moment "
            "slows both. Other work on the host that slows one of the two cores slows every "
            "2-thread frame, but the 1-thread frames only while they run on that core: a ratio "
            "above 2 means they did.\n";
      md << "\n![pixels](performance/scaling-pixels.svg) "
            "![triangles](performance/scaling-triangles.svg)\n";
      md << "\nMarginal cost between successive points (linear growth keeps it flat): "
         << marginal(byPixels) << " ms per megapixel; " << marginal(byTriangles)
         << " ms per million triangles.\n";
    }
    md << "\n## Fragment work\n\nWhat one frame of each workload shades (`tessera render "
          "--stats` prints the same): batches of 16 lanes, their 2x2 quads, the lanes that cover "
          "a pixel (the rest are helper lanes, which give the covered ones their derivatives, as "
          "on "
          "a GPU) and the samples written. Where the entry point allows it, a batch with helper "
          "lanes is not shaded as it is: its covered lanes are shaded packed 16 to a batch, after "
          "their derivatives are taken over the quads (packed batches). Where the entry point has "
          "a block form, an 8x8 block that one triangle covers whole is shaded as one invocation "
          "of 64 lanes (block invocations; each also counts as its four batches).\n\n| workload "
          "| pass | batches | quads | covered lanes | helper lanes | samples written | packed "
          "batches | block invocations |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const Measured& m : results)
      for (const auto& [pass, fw] : m.work)
        md << fmt::format("| {} | {} | {} | {} | {} | {:.1f}% | {} | {} | {} |\n", m.name, pass,
                          fw.batches, fw.quads, fw.coveredLanes, 100.0 * fw.helperShare(),
                          fw.samplesWritten, fw.packedBatches, fw.blocks);
    md << "\n## Memory\n\nEach workload in a fresh process: growth of the resident set from before "
          "the device exists to "
          "its peak over setup and two frames, against what the frame must hold (the graph's peak "
          "transient targets "
          "plus its output, and every buffer and texture the scene binds).\n\n"
       << memTable
       << "\n## Against the targets\n\nFrom this one run. The machine is shared with other work, "
          "so a "
          "ratio near its target can land on either side of it in another run; the README gives "
          "the range over "
          "several runs.\n\n"
       << targets;
  }
  return 0;
}
