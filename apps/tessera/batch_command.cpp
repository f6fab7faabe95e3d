// tessera batch MANIFEST [--shard I/N] [--threads N] [--out DIR] [--summary FILE]
// Renders every job of a manifest (docs/batch.md): a deterministic shard of it, skipping jobs
// whose output exists and matches its recorded checksum; outputs are written atomically, so a
// killed worker never leaves a file that counts as done.
#include "cli_util.hpp"
#include "commands.hpp"
#include "render_job.hpp"

#include "core/sha256.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace tessera::cli {

namespace {

struct BatchOptions {
  std::string manifest, shard = "0/1", out = ".", summary;
  uint32_t threads = 0;
  bool quiet = false, verify = false;
};

struct Job {
  std::string name;
  RenderOptions render;
};

std::vector<Job> readManifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the manifest");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<json> entries;
  auto fail = [&](const std::string& where, const std::string& what) -> void {
    throw std::runtime_error(path + ": " + where + ": " + what);
  };
  try {
    json doc = json::parse(text);
    if (doc.is_object() && doc.contains("jobs")) doc = doc["jobs"];
    if (!doc.is_array())
      fail("/", "expected an array of jobs, an object with \"jobs\", or JSON Lines");
    for (auto& j : doc) entries.push_back(j);
  } catch (const json::parse_error&) {
    // JSON Lines: one job object per non-empty line.
    std::istringstream ss(text);
    std::string line;
    int n = 0;
    while (std::getline(ss, line)) {
      ++n;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      try {
        entries.push_back(json::parse(line));
      } catch (const json::parse_error& e) {
        fail(fmt::format("line {}", n), std::string("invalid JSON: ") + e.what());
      }
    }
  }
  fs::path base = fs::path(path).parent_path();
  std::vector<Job> jobs;
  for (size_t i = 0; i < entries.size(); ++i) {
    const json& e = entries[i];
    std::string where = fmt::format("job {}", i);
    if (!e.is_object()) fail(where, "expected an object");
    auto str = [&](const char* k, const std::string& def) {
      if (!e.contains(k)) return def;
      if (!e[k].is_string()) fail(where + "/" + k, "expected a string");
      return e[k].get<std::string>();
    };
    Job j;
    j.name = str("name", fmt::format("job-{:05}", i));
    std::string scene = str("scene", "demo");
    // Scene files are relative to the manifest; built-in names stay as they are.
    std::string ext = fs::path(scene).extension().string();
    j.render.scene =
        (ext == ".gltf" || ext == ".glb" || ext == ".json") && fs::path(scene).is_relative()
            ? (base / scene).string()
            : scene;
    j.render.output = str("output", j.name + ".png");
    if (fs::path(j.render.output).is_absolute() || j.render.output.find("..") != std::string::npos)
      fail(where + "/output", "must be a relative path inside the output folder");
    j.render.size = str("size", "");
    j.render.effects = str("effects", "");
    j.render.aov = str("aov", "");
    if (e.contains("msaa")) j.render.msaa = e["msaa"].get<uint32_t>();
    if (e.contains("camera")) {
      const json& c = e["camera"];
      CameraOverride co;
      auto v3 = [&](const char* k, glm::vec3& out) {
        if (!c.contains(k)) return;
        if (!c[k].is_array() || c[k].size() != 3)
          fail(where + "/camera/" + k, "expected 3 numbers");
        out = {c[k][0].get<float>(), c[k][1].get<float>(), c[k][2].get<float>()};
      };
      v3("position", co.position);
      v3("target", co.target);
      if (c.contains("yfov")) co.yfov = c["yfov"].get<float>();
      j.render.camera = co;
    } else if (e.contains("frame")) {
      // A turntable: frame f of "frames" orbits the camera around the origin at radius/height.
      const json& f = e["frame"];
      double k = f.value("index", 0), n = f.value("count", 1);
      double r = f.value("radius", 10.5), h = f.value("height", 0.4);
      double a = 2 * 3.14159265358979 * k / std::max(1.0, n);
      CameraOverride co;
      co.position = {float(r * std::sin(a)), float(h), float(r * std::cos(a))};
      co.target = {0.0f, -0.2f, 0.0f};
      j.render.camera = co;
    }
    jobs.push_back(std::move(j));
  }
  return jobs;
}

void writeAtomically(const fs::path& path, const std::string& text) {
  fs::path tmp = path.string() + fmt::format(".tmp-{}", getpid());
  std::ofstream(tmp) << text;
  fs::rename(tmp, path);
}

// --verify: every job of the manifest (all shards) must have its output with a matching
// checksum; writes OUT/index.json and returns 1 if any job is missing or corrupt.
int verifyBatch(const BatchOptions& o) {
  std::vector<Job> all = readManifest(o.manifest);
  json jobs = json::array();
  int bad = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    fs::path out = fs::path(o.out) / all[i].render.output;
    std::string recorded;
    std::ifstream(out.string() + ".sha256") >> recorded;
    std::string actual = fs::exists(out) ? sha256File(out.string()) : "";
    std::string status =
        actual.empty() ? "missing" : (recorded == actual ? "ok" : "checksum mismatch");
    bad += status != "ok";
    jobs.push_back({{"index", i},
                    {"name", all[i].name},
                    {"output", all[i].render.output},
                    {"sha256", actual},
                    {"status", status}});
    if (status != "ok")
      std::fprintf(stderr, "tessera batch --verify: %s: %s\n", all[i].render.output.c_str(),
                   status.c_str());
  }
  writeAtomically(fs::path(o.out) / "index.json",
                  json{{"manifest", o.manifest}, {"jobs", jobs}, {"complete", bad == 0}}.dump(1));
  if (!o.quiet)
    std::fprintf(stderr, "tessera batch --verify: %zu jobs, %d missing or corrupt\n", all.size(),
                 bad);
  return bad ? 1 : 0;
}

int runBatch(const BatchOptions& o) {
  if (o.verify) return verifyBatch(o);
  unsigned shard = 0, shards = 1;
  char extra = 0;
  if (std::sscanf(o.shard.c_str(), "%u/%u%c", &shard, &shards, &extra) != 2 || shards == 0 ||
      shard >= shards)
    throw UsageError("--shard must be I/N with 0 <= I < N, got '" + o.shard + "'");
  std::vector<Job> all = readManifest(o.manifest);
  std::vector<size_t> mine;
  for (size_t i = 0; i < all.size(); ++i)
    if (i % shards == shard)
      mine.push_back(i); // round-robin: N workers cover every job exactly once
  fs::create_directories(o.out);
  json summary = json::array();
  auto t0 = std::chrono::steady_clock::now();
  int failures = 0, rendered = 0, skipped = 0;
  for (size_t k = 0; k < mine.size(); ++k) {
    Job job = all[mine[k]];
    fs::path out = fs::path(o.out) / job.render.output;
    fs::create_directories(out.parent_path());
    fs::path done = out.string() + ".sha256";
    json entry = {{"index", mine[k]}, {"name", job.name}, {"output", job.render.output}};
    // Skip a job whose output exists and matches the checksum recorded when it was written.
    if (fs::exists(out) && fs::exists(done)) {
      std::ifstream in(done);
      std::string recorded;
      in >> recorded;
      if (!recorded.empty() && recorded == sha256File(out.string())) {
        entry["status"] = "skipped";
        entry["sha256"] = recorded;
        summary.push_back(entry);
        ++skipped;
        continue;
      }
    }
    job.render.output = out.string();
    job.render.threads = o.threads;
    job.render.quiet = true;
    RenderSummary rs;
    try {
      runRender(job.render, &rs);
      std::string sum = sha256File(out.string());
      writeAtomically(done, sum + "  " + out.filename().string() + "\n");
      entry["status"] = "rendered";
      entry["sha256"] = sum;
      entry["ms"] = rs.ms;
      entry["stats"] = {{"width", rs.width},         {"height", rs.height},
                        {"triangles", rs.triangles}, {"draws", rs.draws},
                        {"passes", rs.passes},       {"peakTransientBytes", rs.peakTransientBytes}};
      ++rendered;
    } catch (const std::exception& e) {
      entry["status"] = "failed";
      entry["error"] = e.what();
      ++failures;
      std::fprintf(stderr, "tessera batch: %s: %s\n", job.name.c_str(), e.what());
    }
    summary.push_back(entry);
    if (!o.quiet && stderrIsTerminal()) {
      double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      size_t doneJobs = k + 1;
      double eta = rendered ? elapsed / doneJobs * double(mine.size() - doneJobs) : 0;
      std::fprintf(stderr, "\r[shard %u/%u] %zu/%zu jobs, ETA %.0f s   ", shard, shards, doneJobs,
                   mine.size(), eta);
    }
  }
  if (!o.quiet && stderrIsTerminal()) std::fprintf(stderr, "\n");
  std::string summaryPath =
      o.summary.empty()
          ? (fs::path(o.out) / fmt::format("summary-{}-of-{}.json", shard, shards)).string()
          : o.summary;
  writeAtomically(summaryPath, json{{"manifest", o.manifest},
                                    {"shard", shard},
                                    {"shards", shards},
                                    {"rendered", rendered},
                                    {"skipped", skipped},
                                    {"failed", failures},
                                    {"jobs", summary}}
                                   .dump(1));
  if (!o.quiet)
    std::fprintf(stderr, "tessera batch: %d rendered, %d skipped, %d failed; summary %s\n",
                 rendered, skipped, failures, summaryPath.c_str());
  return failures ? 1 : 0;
}

} // namespace

std::function<int()> addBatchCommand(CLI::App& app) {
  auto o = std::make_shared<BatchOptions>();
  CLI::App* b = app.add_subcommand("batch", "Render every job of a manifest (or one shard of it)");
  b->add_option("manifest", o->manifest,
                "Manifest: JSON array of jobs, {\"jobs\": [...]}, or JSON Lines")
      ->required();
  b->add_option("--shard", o->shard, "Render only jobs with index % N == I")->capture_default_str();
  b->add_option("--out", o->out, "Output folder (job outputs are relative to it)")
      ->capture_default_str();
  b->add_option("--threads", o->threads, "Worker threads per render (0 = all cores)");
  b->add_option("--summary", o->summary, "Summary file (default OUT/summary-I-of-N.json)");
  b->add_flag("--quiet", o->quiet, "No progress output");
  b->add_flag(
      "--verify", o->verify,
      "Render nothing: check every job's output against its checksum and write OUT/index.json");
  return [o] { return runBatch(*o); };
}

} // namespace tessera::cli
