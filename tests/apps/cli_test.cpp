// The tessera command as a user runs it: exit codes, one-line messages, outputs written
// atomically, --explain, EXR AOV layers, thread-count independence.
#include "core/image.hpp"

#include <OpenImageIO/imageio.h>
#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {
struct Run {
  int code;
  std::string out; // stdout + stderr
};
Run run(const std::string& args) {
  std::string cmd = std::string(TESSERA_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}
std::string tmp(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("tessera-cli-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return (d / name).string();
}
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
} // namespace

TEST_CASE("the help and version flags exit 0", "[apps][cli]") {
  Run h = run("--help");
  REQUIRE(h.code == 0);
  REQUIRE_THAT(h.out, Catch::Matchers::Contains("render"));
  Run v = run("--version");
  REQUIRE(v.code == 0);
  REQUIRE_THAT(v.out, Catch::Matchers::StartsWith("tessera "));
  REQUIRE(run("render --help").code == 0);
}

TEST_CASE("render writes a PNG of the requested size", "[apps][cli]") {
  std::string out = tmp("demo.png");
  Run r = run("render --size 64x36 --quiet -o " + out);
  REQUIRE(r.code == 0);
  REQUIRE(r.out.empty()); // --quiet prints nothing
  tessera::Image img = tessera::readImage(out);
  REQUIRE(img.width == 64);
  REQUIRE(img.height == 36);
}

TEST_CASE("usage errors exit 2; input errors exit 1 with one line naming the file", "[apps][cli]") {
  REQUIRE(run("render --msaa 3").code == 2);
  REQUIRE(run("render --size 12by3").code == 2);
  REQUIRE(run("render --effects sparkle").code == 2);
  REQUIRE(run("render --frobnicate").code == 2);
  REQUIRE(run("").code == 2);
  Run big = run("render --size 100000x100000 -o " + tmp("big.png"));
  REQUIRE(big.code == 1);
  REQUIRE_THAT(big.out, Catch::Matchers::Contains("exceeds"));
  std::string bad = tmp("bad.gltf");
  std::ofstream(bad) << "{ not json";
  Run b = run("render " + bad + " -o " + tmp("x.png"));
  REQUIRE(b.code == 1);
  REQUIRE_THAT(b.out, Catch::Matchers::Contains(bad) && Catch::Matchers::Contains("invalid JSON"));
  REQUIRE(std::count(b.out.begin(), b.out.end(), '\n') == 1);
  Run missing = run("render " + tmp("nope.glb"));
  REQUIRE(missing.code == 1);
  REQUIRE_THAT(missing.out, Catch::Matchers::Contains("nope.glb"));
}

TEST_CASE("a failed render leaves an existing output untouched", "[apps][cli]") {
  std::string out = tmp("keep.png");
  std::ofstream(out) << "precious";
  std::string bad = tmp("broken.gltf");
  std::ofstream(bad) << R"({"asset": {"version": "2.0"}, "meshes": 5})";
  REQUIRE(run("render " + bad + " -o " + out).code == 1);
  REQUIRE(slurp(out) == "precious");
  for (auto& e : fs::directory_iterator(fs::path(out).parent_path()))
    REQUIRE(e.path().filename().string().find(".tmp-") == std::string::npos); // no partial files
}

TEST_CASE("the explain flag prints the compiled graph without rendering", "[apps][cli]") {
  std::string out = tmp("explain.png");
  Run r = run("render ssao --explain -o " + out);
  REQUIRE(r.code == 0);
  REQUIRE_THAT(r.out, Catch::Matchers::Contains("gbuffer") &&
                          Catch::Matchers::Contains("ssao blur") &&
                          Catch::Matchers::Contains("peak transient memory"));
  REQUIRE_FALSE(fs::exists(out));
}

TEST_CASE("EXR output is linear half float with AOV layers named per OpenEXR convention",
          "[apps][cli][exr]") {
  std::string out = tmp("aov.exr");
  REQUIRE(
      run("render ssao --size 48x27 --effects ssao --aov depth,normal,albedo,ao --quiet -o " + out)
          .code == 0);
  auto in = OIIO::ImageInput::open(out);
  REQUIRE(in);
  const auto& spec = in->spec();
  std::vector<std::string> names(spec.channelnames.begin(), spec.channelnames.end());
  for (const char* n : {"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "albedo.R", "AO"})
    REQUIRE(std::find(names.begin(), names.end(), n) != names.end());
  REQUIRE(spec.format == OIIO::TypeDesc::HALF);
  REQUIRE(run("render --aov depth -o " + tmp("no.png")).code == 2); // AOVs need EXR
}

TEST_CASE("output bytes do not depend on the thread count", "[apps][cli][determinism]") {
  std::string a = tmp("t1.png"), b = tmp("t2.png"), c = tmp("t5.png");
  REQUIRE(run("render post --size 80x45 --quiet --threads 1 -o " + a).code == 0);
  REQUIRE(run("render post --size 80x45 --quiet --threads 2 -o " + b).code == 0);
  REQUIRE(run("render post --size 80x45 --quiet --threads 5 -o " + c).code == 0);
  REQUIRE(slurp(a) == slurp(b));
  REQUIRE(slurp(a) == slurp(c));
}

TEST_CASE("an interrupted render leaves no partial file and the old output untouched",
          "[apps][cli][signal]") {
  std::string out = tmp("interrupted.png");
  std::ofstream(out) << "previous render";
  // A render long enough to interrupt: SIGINT after 300 ms.
  std::string cmd = std::string("timeout -s INT 0.3 ") + TESSERA_CLI +
                    " render ssao --size 2400x1600 --quiet -o " + out;
  int status = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) != 0); // timeout reports the interrupted command
  REQUIRE(slurp(out) == "previous render");
  for (auto& e : fs::directory_iterator(fs::path(out).parent_path()))
    REQUIRE(e.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("pixel history on the command line: a table and JSON", "[apps][cli][history]") {
  std::string out = tmp("hist.png"), json = tmp("hist.json");
  Run r = run("render demo --size 80x45 --pixel 40,22 --pixel-json " + json + " --quiet -o " + out);
  REQUIRE(r.code == 0);
  REQUIRE_THAT(r.out, Catch::Matchers::Contains("pixel history of (40, 22)") &&
                          Catch::Matchers::Contains("written") &&
                          Catch::Matchers::Contains("after the pass"));
  REQUIRE_THAT(slurp(json), Catch::Matchers::Contains("\"fate\": \"written\""));
  REQUIRE(run("render --pixel 9999,1 -o " + out).code == 2);
  REQUIRE(run("render --pixel-json x.json -o " + out).code == 2);
}
