// Benchmarks of the studio's interactive path (Google Benchmark): one pose request — ARAP (or LBS) on the
// project's mesh, the deformed scene written as SVG — for the README's dancer on the 256² canvas, in
// process (ProjectStore::pose) and through HTTP on loopback (the page's round trip). The issue asks for
// < 50 ms per answer on the 2-core dev machine. A rig change factorises the ARAP system at once (so no pose
// request pays for it); the re-rig with that factorisation is timed separately.
#include <benchmark/benchmark.h>
#include <httplib.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/studio/studio.h"
#include "studio/projects.h"
#include "studio/workspace.h"
#include "test_paths.h"

namespace fs = std::filesystem;
namespace st = aniclipart::studio;
using nlohmann::json;

namespace {

fs::path bench_workspace(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("aniclipart_studio_bench_" + name);
  fs::remove_all(d);
  return d;
}

std::string dancer() { return aniclipart::core::read_file(std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg"); }

// The rest keypoints with the right wrist raised by (15, −12) px.
std::vector<aniclipart::svg::Vec2> raised(const json& view) {
  std::vector<aniclipart::svg::Vec2> k;
  for (const auto& p : view["rig"]["keypoints"]) k.push_back({p[0].get<double>(), p[1].get<double>()});
  k.at(6).x += 15, k.at(6).y -= 12;
  return k;
}

void BM_StudioPose_InProcess(benchmark::State& state, const char* method) {
  st::Workspace ws(bench_workspace(std::string("inproc_") + method));
  st::ProjectStore store(ws);
  const json view = store.create(dancer(), "dancer.svg");
  const std::string id = view["id"];
  const auto k = raised(view);
  store.pose(id, k, method);  // factorisation, once per rig
  double vertices = 0;
  for (auto _ : state) {
    const json out = store.pose(id, k, method);
    vertices = static_cast<double>(out["layers"][0]["vertices"].size());
    benchmark::DoNotOptimize(out);
  }
  state.counters["mesh_vertices"] = vertices;
}
BENCHMARK_CAPTURE(BM_StudioPose_InProcess, arap, "arap")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_StudioPose_InProcess, lbs, "lbs")->Unit(benchmark::kMillisecond);

// A keypoint dropped in rig mode: re-rig around the edited keypoints (mesh, bindings, rig.json) and the
// ARAP factorisation, then the first pose.
void BM_StudioRig_EditedKeypoints_ThenPose(benchmark::State& state) {
  st::Workspace ws(bench_workspace("first"));
  st::ProjectStore store(ws);
  const json view = store.create(dancer(), "dancer.svg");
  const std::string id = view["id"];
  const auto k = raised(view);
  st::EditedRig e;
  for (const auto& p : view["rig"]["keypoints"]) e.keypoints.push_back({p[0].get<double>(), p[1].get<double>()});
  for (const auto& b : view["rig"]["bones"]) e.bones.push_back({b[0].get<int>(), b[1].get<int>()});
  double pose_ms = 0;
  for (auto _ : state) {
    e.keypoints[6].x += 0.5;
    store.rig(id, st::RigSettings{}, e);
    pose_ms = store.pose(id, k, "arap")["ms"].get<double>();
  }
  state.counters["first_pose_ms"] = pose_ms;
}
BENCHMARK(BM_StudioRig_EditedKeypoints_ThenPose)->Iterations(5)->Unit(benchmark::kMillisecond);

// What the page waits for: POST /api/projects/{id}/pose on loopback, JSON in and out.
void BM_StudioPose_Http(benchmark::State& state) {
  st::StudioOptions o;
  o.port = 0;
  o.workspace = bench_workspace("http").string();
  st::StudioServer server(o);
  httplib::Client c("127.0.0.1", server.start());
  auto created = c.Post("/api/projects/example", "{}", "application/json");
  const json view = json::parse(created->body);
  json kp = view["rig"]["keypoints"];
  kp[6][0] = kp[6][0].get<double>() + 15;
  kp[6][1] = kp[6][1].get<double>() - 12;
  const std::string path = "/api/projects/" + view["id"].get<std::string>() + "/pose";
  const std::string body = json{{"keypoints", kp}}.dump();
  c.Post(path.c_str(), body, "application/json");
  size_t bytes = 0;
  for (auto _ : state) {
    auto r = c.Post(path.c_str(), body, "application/json");
    if (!r || r->status != 200) state.SkipWithError("pose request failed");
    bytes = r ? r->body.size() : 0;
  }
  state.counters["response_KiB"] = static_cast<double>(bytes) / 1024.0;
}
BENCHMARK(BM_StudioPose_Http)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
