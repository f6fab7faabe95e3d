// Capture round trip: a recorded frame reads back through the trace reader; damaged traces are
// rejected with the JSON location of the problem.
#include "core/trace_reader.hpp"
#include "core/trace_recorder.hpp"
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

using namespace tessera;
using namespace tessera::test;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

TEST_CASE("a captured frame reads back through the trace reader", "[core][trace]") {
  Harness h;
  TraceRecorder rec;
  h.device->setRecorder(&rec);
  h.module = h.device->createShaderModule(testShaderModule()); // recreated under the recorder
  auto t = h.target(8, 8);
  h.draw(t, h.colorPipeline(TextureFormat::RGBA8Unorm),
         h.vertices(quad(-1, -1, 1, 1, 0.5f, 1, 0, 0, 1)), 6);
  rec.readback(*t, "color");
  fs::path stem = fs::temp_directory_path() / ("tessera-trace-" + std::to_string(::getpid()));
  rec.write(stem.string());
  std::ifstream in(stem.string() + ".json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  uint64_t blob = fs::file_size(stem.string() + ".bin");
  TraceSummary s = readTrace(text, blob);
  REQUIRE(s.submits == 1);
  REQUIRE(s.draws == 1);
  REQUIRE(s.readbacks == 1);
  REQUIRE(s.objects >= 4); // buffer, texture, shader module, pipeline

  auto doc = nlohmann::json::parse(text);
  auto broken = doc;
  broken["commands"].push_back({{"op", "teleport"}});
  REQUIRE_THROWS_WITH(readTrace(broken.dump(), blob), Contains("unknown operation 'teleport'"));
  broken = doc;
  broken["readback"][0]["texture"] = 999;
  REQUIRE_THROWS_WITH(readTrace(broken.dump(), blob),
                      Contains("/readback/0/texture") && Contains("999"));
  for (auto& c : broken["commands"])
    if (c["op"] == "writeBuffer") c["data"]["size"] = blob + 1;
  REQUIRE_THROWS_WITH(readTrace(broken.dump(), blob), Contains("outside the blob file"));
  REQUIRE_THROWS_AS(readTrace("{\"format\": 7}", 0), TraceError);
  REQUIRE_THROWS_AS(readTrace("not json", 0), TraceError);
}
