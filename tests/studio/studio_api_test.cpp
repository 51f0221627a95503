// The studio's JSON API against a real server on an ephemeral loopback port (cpp-httplib client):
// every endpoint, bad input for each, path traversal, concurrency, a fuzzed request stream, and a run
// with the tiny model from start to download.
#include "aniclipart/studio/studio.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <sys/stat.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "aniclipart/core/atomic_file.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using nlohmann::json;
using aniclipart::studio::StudioOptions;
using aniclipart::studio::StudioServer;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(aniclipart::test::temp_dir()) / ("studio_api_" + name);
  fs::remove_all(d);
  return d;
}

std::string tiny_model() { return aniclipart::test::shared_path("fixtures/tiny-t2v"); }

std::string file_bytes(const std::string& path) { return aniclipart::core::read_file(path); }

// A server on a free port with its own workspace, and a client for it.
struct Studio {
  explicit Studio(const std::string& name, std::string model = tiny_model(), size_t max_upload = 8u << 20) {
    StudioOptions o;
    o.port = 0;
    o.workspace = fresh_dir(name).string();
    o.model = std::move(model);
    o.max_upload_bytes = max_upload;
    workspace = o.workspace;
    server = std::make_unique<StudioServer>(o);
    port = server->start();
    client = std::make_unique<httplib::Client>("127.0.0.1", port);
    client->set_read_timeout(120, 0);
  }
  json get(const std::string& path, int want = 200) {
    auto r = client->Get(path.c_str());
    EXPECT_TRUE(r) << path;
    if (!r) return {};
    EXPECT_EQ(r->status, want) << path << ": " << r->body;
    return json::parse(r->body, nullptr, false);
  }
  json post(const std::string& path, const json& body, int want = 200) {
    auto r = client->Post(path.c_str(), body.dump(), "application/json");
    EXPECT_TRUE(r) << path;
    if (!r) return {};
    EXPECT_EQ(r->status, want) << path << ": " << r->body;
    return json::parse(r->body, nullptr, false);
  }
  json upload(const std::string& bytes, const std::string& name, int want = 201) {
    auto r = client->Post(("/api/projects?name=" + name).c_str(), bytes, "application/octet-stream");
    EXPECT_TRUE(r);
    if (!r) return {};
    EXPECT_EQ(r->status, want) << r->body;
    return json::parse(r->body, nullptr, false);
  }
  json example() { return post("/api/projects/example", json::object(), 201); }
  // Waits until run `id` has one of `statuses` (or the timeout passes); returns its last view.
  json wait_run(const std::string& id, std::vector<std::string> statuses, double seconds = 120) {
    json v;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      v = get("/api/runs/" + id);
      if (std::find(statuses.begin(), statuses.end(), v.value("status", "")) != statuses.end()) return v;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ADD_FAILURE() << "run " << id << " did not reach the status in time: " << v.dump();
    return v;
  }
  std::string workspace;
  std::unique_ptr<StudioServer> server;
  int port = 0;
  std::unique_ptr<httplib::Client> client;
};

json tiny_run(const std::string& project, int steps = 2) {
  return {{"project", project}, {"prompt", "a person dancing"}, {"frames", 4}, {"steps", steps},
          {"render_size", 64}, {"loop_count", 1}};
}

}  // namespace

TEST(studio_api, status_and_the_page) {
  Studio s("status");
  const json st = s.get("/api/status");
  EXPECT_TRUE(st["model"]["ok"].get<bool>());
  EXPECT_EQ(st["workspace"], fs::absolute(s.workspace).lexically_normal().string());
  auto page = s.client->Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);
  EXPECT_NE(page->body.find("app.js"), std::string::npos);
  auto js = s.client->Get("/static/app.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_NE(js->get_header_value("Content-Type").find("javascript"), std::string::npos);
  EXPECT_EQ(s.get("/static/nothing.js", 404)["error"].is_string(), true);
  EXPECT_EQ(s.get("/no/such/route", 404)["error"].is_string(), true);
  // Without a model the status says how to get one; rigging still works.
  Studio none("status_none", fresh_dir("no_model_here").string());
  const json st2 = none.get("/api/status");
  EXPECT_FALSE(st2["model"]["ok"].get<bool>());
  EXPECT_NE(st2["model"]["message"].get<std::string>().find("text-to-video-ms-1.7b"), std::string::npos);
  const json p = none.example();
  EXPECT_EQ(p["rig"]["template"], "human");
  const json refused = none.post("/api/runs", tiny_run(p["id"]), 409);
  EXPECT_NE(refused["error"].get<std::string>().find("CC-BY-NC-4.0"), std::string::npos);
}

TEST(studio_api, projects_upload_list_view_source_and_bad_uploads) {
  Studio s("projects", tiny_model(), 1u << 20);
  const json ex = s.example();
  EXPECT_EQ(ex["kind"], "svg");
  EXPECT_EQ(ex["rig"]["keypoints"].size(), 13u);  // the person template
  EXPECT_EQ(ex["rig"]["names"][0], "head");
  ASSERT_FALSE(ex["rig"]["layers"].empty());
  EXPECT_GT(ex["rig"]["layers"][0]["faces"].size(), 50u);
  const json dog = s.upload(file_bytes(aniclipart::test::data_path("rig/dog.svg")), "dog.svg");
  EXPECT_EQ(dog["name"], "dog.svg");
  const json list = s.get("/api/projects");
  ASSERT_EQ(list["projects"].size(), 2u);
  EXPECT_EQ(s.get("/api/projects/" + dog["id"].get<std::string>())["id"], dog["id"]);
  auto src = s.client->Get(("/api/projects/" + ex["id"].get<std::string>() + "/source").c_str());
  ASSERT_TRUE(src);
  EXPECT_EQ(src->get_header_value("Content-Type"), "image/svg+xml");
  EXPECT_NE(src->body.find("viewBox=\"0 0 256 256\""), std::string::npos) << src->body.substr(0, 200);
  // Bad uploads: a JSON error each, and no project left behind.
  EXPECT_NE(s.upload("", "empty.svg", 400)["error"].get<std::string>().find("empty"), std::string::npos);
  EXPECT_NE(s.upload("hello world", "notes.txt", 400)["error"].get<std::string>().find("not an SVG or PNG"),
            std::string::npos);
  const json broken = s.upload("<svg xmlns='http://www.w3.org/2000/svg'><path d='M 0 0 L", "broken.svg", 400);
  EXPECT_NE(broken["error"].get<std::string>().find("broken.svg"), std::string::npos) << broken.dump();
  EXPECT_EQ(s.upload("<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'/>", "blank.svg", 400)["error"]
                .is_string(),
            true);
  auto big = s.client->Post("/api/projects?name=big.svg", std::string(2u << 20, 'x'), "image/svg+xml");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  EXPECT_NE(json::parse(big->body)["error"].get<std::string>().find("1 MiB"), std::string::npos) << big->body;
  EXPECT_EQ(s.get("/api/projects")["projects"].size(), 2u);
}

TEST(studio_api, png_projects_rig_and_pose_as_bitmaps) {
  Studio s("png");
  // The README's dancer as a PNG (rendered by librsvg, which scripts/setup.sh installs).
  const std::string png_path = (fresh_dir("png_input") / "dancer.png").string();
  fs::create_directories(fs::path(png_path).parent_path());
  const std::string cmd = "rsvg-convert -w 300 " + std::string(ANICLIPART_SOURCE_DIR) + "/examples/clipart/dancer.svg -o " +
                          png_path;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const json p = s.upload(file_bytes(png_path), "dancer.png");
  EXPECT_EQ(p["kind"], "png");
  ASSERT_EQ(p["image_rect"].size(), 4u);
  auto src = s.client->Get(("/api/projects/" + p["id"].get<std::string>() + "/source").c_str());
  ASSERT_TRUE(src);
  EXPECT_EQ(src->get_header_value("Content-Type"), "image/png");
  json kp = p["rig"]["keypoints"];
  kp[0][0] = kp[0][0].get<double>() + 8;
  const json posed = s.post("/api/projects/" + p["id"].get<std::string>() + "/pose", {{"keypoints", kp}});
  EXPECT_EQ(posed["png"].get<std::string>().rfind("data:image/png;base64,", 0), 0u);
  const json rest = s.post("/api/projects/" + p["id"].get<std::string>() + "/pose", {{"keypoints", p["rig"]["keypoints"]}});
  EXPECT_NE(posed["png"], rest["png"]);
}

TEST(studio_api, rig_edits_templates_settings_and_rig_files) {
  Studio s("rig");
  const json p = s.example();
  const std::string id = p["id"];
  // Template switch and mesh settings.
  const json none = s.post("/api/projects/" + id + "/rig", {{"template", "none"}, {"max_area", 60}});
  EXPECT_EQ(none["rig"]["template"], "none");
  EXPECT_EQ(none["settings"]["max_area"], 60);
  EXPECT_LT(none["rig"]["layers"][0]["faces"].size(), p["rig"]["layers"][0]["faces"].size());
  const json human = s.post("/api/projects/" + id + "/rig", {{"template", "human"}, {"max_area", 30}});
  EXPECT_EQ(human["rig"]["keypoints"].size(), 13u);
  // A dragged keypoint: kept where the user put it, mesh rebuilt around it, names and bones kept.
  json kp = human["rig"]["keypoints"];
  kp[6][0] = kp[6][0].get<double>() + 4;
  kp[6][1] = kp[6][1].get<double>() + 3;
  const json moved = s.post("/api/projects/" + id + "/rig",
                            {{"keypoints", kp}, {"bones", human["rig"]["bones"]}, {"names", human["rig"]["names"]}});
  EXPECT_EQ(moved["rig"]["template"], "given");
  EXPECT_NEAR(moved["rig"]["keypoints"][6][0].get<double>(), kp[6][0].get<double>(), 1e-9);
  EXPECT_EQ(moved["rig"]["names"][6], human["rig"]["names"][6]);
  EXPECT_EQ(moved["rig"]["bones"], human["rig"]["bones"]);
  // Added and deleted keypoints.
  json fewer = kp;
  fewer.erase(fewer.begin() + 12);
  json bones = json::array();
  for (const auto& b : human["rig"]["bones"])
    if (b[0] != 12 && b[1] != 12) bones.push_back(b);
  EXPECT_EQ(s.post("/api/projects/" + id + "/rig", {{"keypoints", fewer}, {"bones", bones}})["rig"]["keypoints"].size(), 12u);
  // Bad edits: a JSON error, and the rig stays as it was.
  const json before = s.get("/api/projects/" + id);
  json outside = fewer;
  outside[0] = {1, 1};
  EXPECT_TRUE(s.post("/api/projects/" + id + "/rig", {{"keypoints", outside}}, 400)["error"].is_string());
  EXPECT_TRUE(s.post("/api/projects/" + id + "/rig", {{"keypoints", fewer}, {"bones", {{0, 40}}}}, 400)["error"].is_string());
  EXPECT_TRUE(s.post("/api/projects/" + id + "/rig", {{"keypoints", "nope"}}, 400)["error"].is_string());
  EXPECT_TRUE(s.post("/api/projects/" + id + "/rig", {{"template", "person"}}, 400)["error"].is_string());
  EXPECT_TRUE(s.post("/api/projects/" + id + "/rig", {{"max_area", -3}}, 400)["error"].is_string());
  auto raw = s.client->Post(("/api/projects/" + id + "/rig").c_str(), "{not json", "application/json");
  ASSERT_TRUE(raw);
  EXPECT_EQ(raw->status, 400);
  EXPECT_EQ(s.get("/api/projects/" + id)["rig"], before["rig"]);
  // rig.json: download, upload back, refuse garbage and a rig of another kind.
  auto file = s.client->Get(("/api/projects/" + id + "/rig.json").c_str());
  ASSERT_TRUE(file);
  EXPECT_NE(file->get_header_value("Content-Disposition").find("attachment"), std::string::npos);
  s.post("/api/projects/" + id + "/rig", {{"template", "none"}});
  auto put = s.client->Put(("/api/projects/" + id + "/rig.json").c_str(), file->body, "application/json");
  ASSERT_TRUE(put);
  EXPECT_EQ(put->status, 200) << put->body;
  EXPECT_EQ(json::parse(put->body)["rig"]["keypoints"].size(), 12u);
  auto junk = s.client->Put(("/api/projects/" + id + "/rig.json").c_str(), "{\"format\": \"x\"}", "application/json");
  ASSERT_TRUE(junk);
  EXPECT_EQ(junk->status, 400);
}

TEST(studio_api, pose_deforms_fast_and_checks_its_input) {
  Studio s("pose");
  const json p = s.example();
  const std::string id = p["id"];
  json kp = p["rig"]["keypoints"];
  kp[6][0] = kp[6][0].get<double>() + 20;  // raise a wrist
  kp[6][1] = kp[6][1].get<double>() - 15;
  const json rest = s.post("/api/projects/" + id + "/pose", {{"keypoints", p["rig"]["keypoints"]}});
  const json a = s.post("/api/projects/" + id + "/pose", {{"keypoints", kp}});
  ASSERT_TRUE(a["svg"].is_string());
  EXPECT_NE(a["svg"], rest["svg"]);
  EXPECT_EQ(a["layers"][0]["vertices"].size(), p["rig"]["layers"][0]["vertices"].size());
  // The handle vertex follows its keypoint.
  double best = 1e9;
  for (const auto& v : a["layers"][0]["vertices"])
    best = std::min(best, std::hypot(v[0].get<double>() - kp[6][0].get<double>(), v[1].get<double>() - kp[6][1].get<double>()));
  EXPECT_LT(best, 1.0);
  const json l = s.post("/api/projects/" + id + "/pose", {{"keypoints", kp}, {"method", "lbs"}});
  EXPECT_NE(l["svg"], a["svg"]);
  std::cout << "[studio] pose round trip on the server: " << a["ms"] << " ms (ARAP, after the first)\n";
  EXPECT_TRUE(s.post("/api/projects/" + id + "/pose", {{"keypoints", {{1, 2}}}}, 400)["error"].is_string());
  EXPECT_TRUE(s.post("/api/projects/" + id + "/pose", {{"keypoints", kp}, {"method", "mls"}}, 400)["error"].is_string());
  EXPECT_TRUE(s.post("/api/projects/" + id + "/pose", json::object(), 400)["error"].is_string());
  json huge = kp;
  huge[0][0] = 1e300;
  EXPECT_TRUE(s.post("/api/projects/" + id + "/pose", {{"keypoints", huge}}, 400)["error"].is_string());
}

TEST(studio_api, nothing_outside_the_workspace_can_be_named) {
  Studio s("traversal");
  const json p = s.example();
  for (const std::string& path : std::vector<std::string>{"/api/projects/..%2F..%2Fetc%2Fpasswd/source", "/api/projects/../../etc/passwd", "/api/projects/p0000000000/source",
        "/api/projects/P" + p["id"].get<std::string>().substr(1) + "/source", "/api/runs/..%2Fprojects/anim.json",
        "/api/runs/r0000000000/export/gif", "/static/..%2F..%2Fstudio.h", "/static/../CMakeLists.txt"}) {
    auto r = s.client->Get(path.c_str());
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path << ": " << r->body;
    EXPECT_EQ(r->body.find("root:"), std::string::npos);
  }
  // An upload name is only a label: its directories are dropped, the file stays in the project.
  const std::string outside = (fs::path(s.workspace).parent_path() / "studio_escape.svg").string();
  fs::remove(outside);
  const json q = s.upload(file_bytes(aniclipart::test::data_path("rig/dog.svg")), "..%2F..%2Fstudio_escape.svg");
  EXPECT_EQ(q["name"], "studio_escape.svg");
  EXPECT_FALSE(fs::exists(outside));
  for (const auto& e : fs::recursive_directory_iterator(s.workspace))
    EXPECT_EQ(e.path().lexically_relative(s.workspace).string().find(".."), std::string::npos) << e.path();
}

TEST(studio_api, concurrent_requests_all_answer) {
  Studio s("concurrent");
  const json p = s.example();
  const std::string id = p["id"];
  std::atomic<int> ok{0}, bad{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      httplib::Client c("127.0.0.1", s.port);
      c.set_read_timeout(60, 0);
      for (int i = 0; i < 12; ++i) {
        json kp = p["rig"]["keypoints"];
        kp[5][0] = kp[5][0].get<double>() + (t + i) % 7;
        auto r = (i % 3 == 0) ? c.Get(("/api/projects/" + id).c_str())
                              : c.Post(("/api/projects/" + id + "/pose").c_str(), json{{"keypoints", kp}}.dump(),
                                       "application/json");
        (r && r->status == 200 ? ok : bad)++;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok.load(), 96);
  EXPECT_EQ(bad.load(), 0);
}

TEST(studio_api, fuzzed_requests_never_bring_it_down) {
  Studio s("fuzz");
  const json p = s.example();
  const std::string id = p["id"];
  std::mt19937 rng(12345);
  const std::vector<std::string> paths{"/api/projects", "/api/projects/" + id, "/api/projects/" + id + "/rig",
                                       "/api/projects/" + id + "/pose", "/api/projects/" + id + "/rig.json",
                                       "/api/projects/" + id + "/source", "/api/runs", "/api/runs/r0123456789",
                                       "/api/runs/r0123456789/stop", "/api/projects/example", "/api/status",
                                       "/static/app.js", "/api/projects/%00", "/api/runs/x/export/gif"};
  const std::vector<std::string> bodies{"", "{}", "[]", "null", "{\"keypoints\": [[1e309, 2]]}", "{\"keypoints\": 5}",
                                        "{\"project\": 7, \"prompt\": []}", "{\"template\": {}}", "\x89PNG\r\n\x1a\n....",
                                        "<svg", "{\"bones\": [[-1, 2]], \"keypoints\": [[1, 2], [3, 4]]}",
                                        "{\"project\": \"" + id + "\", \"prompt\": \"x\", \"frames\": -4}",
                                        "{\"project\": \"" + id + "\", \"prompt\": \"x\", \"steps\": 99999999}",
                                        "{\"project\": \"" + id + "\", \"prompt\": \"x\", \"deformation\": \"mls\"}"};
  int answered = 0;
  for (int i = 0; i < 300; ++i) {
    std::string path = paths[rng() % paths.size()];
    if (rng() % 5 == 0) path += "/" + std::string(1 + rng() % 5, static_cast<char>('a' + rng() % 26));
    std::string body = bodies[rng() % bodies.size()];
    if (rng() % 4 == 0) {
      for (int k = 0; k < 20; ++k) body += static_cast<char>(rng() % 256);
    }
    httplib::Result r = (rng() % 3 == 0) ? s.client->Get(path.c_str())
                        : (rng() % 2)   ? s.client->Post(path.c_str(), body, "application/json")
                                        : s.client->Put(path.c_str(), body, "application/json");
    ASSERT_TRUE(r) << "no answer to request " << i << " " << path;
    EXPECT_GE(r->status, 200);
    EXPECT_LT(r->status, 600);
    if (r->status >= 400) EXPECT_TRUE(json::parse(r->body, nullptr, false).contains("error")) << path << " " << r->body;
    ++answered;
  }
  EXPECT_EQ(answered, 300);
  EXPECT_TRUE(s.get("/api/status")["model"]["ok"].get<bool>());
  EXPECT_EQ(s.get("/api/projects/" + id)["id"], id);
}

TEST(studio_api, a_tiny_run_start_progress_done_download) {
  Studio s("run");
  const json p = s.example();
  // Progress arrives as Server-Sent Events.
  std::atomic<bool> saw_step{false}, saw_done{false};
  std::string stream;
  std::thread sse([&] {
    httplib::Client c("127.0.0.1", s.port);
    c.set_read_timeout(180, 0);
    c.Get("/api/events", [&](const char* data, size_t n) {
      stream.append(data, n);
      if (stream.find("\"status\":\"running\"") != std::string::npos && stream.find("\"step\":1") != std::string::npos)
        saw_step = true;
      if (stream.find("\"status\":\"done\"") != std::string::npos) saw_done = true;
      return !saw_done.load();
    });
  });
  const json run = s.post("/api/runs", tiny_run(p["id"]), 202);
  EXPECT_EQ(run["status"], "queued");
  const std::string id = run["id"];
  const json done = s.wait_run(id, {"done", "failed"});
  ASSERT_EQ(done["status"], "done") << done.dump();
  EXPECT_EQ(done["step"], 2);
  EXPECT_TRUE(done["has_anim"].get<bool>());
  sse.join();
  EXPECT_TRUE(saw_step.load()) << stream.substr(0, 2000);
  EXPECT_TRUE(saw_done.load());
  EXPECT_NE(stream.find("event: run\ndata: {"), std::string::npos);
  // Downloads.
  auto gif = s.client->Get(("/api/runs/" + id + "/export/gif").c_str());
  ASSERT_TRUE(gif);
  ASSERT_EQ(gif->status, 200);
  EXPECT_EQ(gif->body.substr(0, 6), "GIF89a");
  EXPECT_NE(gif->get_header_value("Content-Disposition").find("attachment"), std::string::npos);
  auto lottie = s.client->Get(("/api/runs/" + id + "/export/lottie").c_str());
  ASSERT_TRUE(lottie);
  const json lj = json::parse(lottie->body);
  EXPECT_TRUE(lj.contains("layers"));
  EXPECT_EQ(lj["op"].get<double>() - lj["ip"].get<double>(), 4);
  for (const std::string f : std::vector<std::string>{"mp4", "webp", "png", "sprite", "svg", "svg-frames", "dotlottie", "html"}) {
    auto r = s.client->Get(("/api/runs/" + id + "/export/" + f).c_str());
    ASSERT_TRUE(r) << f;
    EXPECT_EQ(r->status, 200) << f << ": " << r->body.substr(0, 300);
    EXPECT_GT(r->body.size(), 100u) << f;
  }
  auto html = s.client->Get(("/api/runs/" + id + "/export/html").c_str());
  EXPECT_EQ(html->get_header_value("Content-Disposition"), "");  // shown inline (the page's player)
  EXPECT_EQ(s.get("/api/runs/" + id + "/export/avi", 400)["error"].get<std::string>().find("unknown output format"), 0u);
  auto anim = s.client->Get(("/api/runs/" + id + "/anim.json").c_str());
  EXPECT_EQ(json::parse(anim->body)["format"], "aniclipart-animation");
  auto preview = s.client->Get(("/api/runs/" + id + "/preview.gif").c_str());
  EXPECT_EQ(preview->status, 200);
  // The run folder's outputs are readable by others (umask), the GIF included.
  struct stat st {};
  ASSERT_EQ(::stat((fs::path(s.workspace) / "runs" / id / "animation.gif").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  EXPECT_EQ(s.get("/api/runs")["runs"][0]["id"], id);
}

TEST(studio_api, stop_resume_queue_and_a_failing_run_leaves_the_others_running) {
  Studio s("queue");
  const json p = s.example();
  const json q = s.upload(file_bytes(aniclipart::test::data_path("rig/dog.svg")), "dog.svg");
  const json long_run = s.post("/api/runs", tiny_run(p["id"], 400), 202);
  const json doomed = s.post("/api/runs", tiny_run(q["id"]), 202);
  const json after = s.post("/api/runs", tiny_run(p["id"]), 202);
  EXPECT_EQ(s.get("/api/runs/" + doomed["id"].get<std::string>())["status"], "queued");
  // The second run's project loses its rig file before the run starts: it will fail on its own.
  aniclipart::core::write_file_atomic((fs::path(s.workspace) / "projects" / q["id"].get<std::string>() / "rig.json").string(),
                                      "{\"broken\": true}");
  // Stop the long run once it has made progress; it is resumable.
  const std::string lid = long_run["id"];
  for (int i = 0; i < 600 && s.get("/api/runs/" + lid)["step"].get<int>() < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const json stopping = s.post("/api/runs/" + lid + "/stop", json::object());
  EXPECT_TRUE(stopping["status"] == "stopping" || stopping["status"] == "stopped") << stopping.dump();
  const json stopped = s.wait_run(lid, {"stopped"});
  EXPECT_TRUE(stopped["has_anim"].get<bool>());
  const int at = stopped["step"];
  EXPECT_LT(at, 400);
  const json failed = s.wait_run(doomed["id"], {"failed"});
  EXPECT_FALSE(failed.value("error", "").empty());
  EXPECT_EQ(s.wait_run(after["id"], {"done", "failed"})["status"], "done");
  // Bad transitions.
  EXPECT_TRUE(s.post("/api/runs/" + after["id"].get<std::string>() + "/stop", json::object(), 400)["error"].is_string());
  EXPECT_TRUE(s.post("/api/runs/" + lid + "/stop", json::object(), 400)["error"].is_string());
  // Resume continues from the checkpoint; shorten the wait by stopping again and checking the step grew.
  const json resumed = s.post("/api/runs/" + lid + "/resume", json::object());
  EXPECT_EQ(resumed["status"], "queued");
  for (int i = 0; i < 600 && s.get("/api/runs/" + lid)["step"].get<int>() <= at + 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  s.post("/api/runs/" + lid + "/stop", json::object());
  const json again = s.wait_run(lid, {"stopped"});
  EXPECT_GT(again["step"].get<int>(), at);
  // Requests for runs that cannot start.
  EXPECT_TRUE(s.post("/api/runs", {{"project", p["id"]}}, 400)["error"].is_string());  // no prompt
  EXPECT_TRUE(s.post("/api/runs", {{"project", "p0000000000"}, {"prompt", "x"}}, 404)["error"].is_string());
  EXPECT_TRUE(s.post("/api/runs", {{"project", p["id"]}, {"prompt", "x"}, {"loss", "xclip"}}, 409)["error"].is_string());
  EXPECT_TRUE(s.post("/api/runs", {{"project", p["id"]}, {"prompt", "x"}, {"frames", "many"}}, 400)["error"].is_string());
  // A restarted server finds the runs again; the stopped one can still be resumed.
  const std::string ws = s.workspace;
  s.client.reset();
  s.server.reset();
  StudioOptions o;
  o.port = 0;
  o.workspace = ws;
  o.model = tiny_model();
  StudioServer again_server(o);
  httplib::Client c("127.0.0.1", again_server.start());
  auto list = c.Get("/api/runs");
  ASSERT_TRUE(list);
  EXPECT_EQ(json::parse(list->body)["runs"].size(), 3u);
  auto one = c.Get(("/api/runs/" + lid).c_str());
  EXPECT_EQ(json::parse(one->body)["status"], "stopped");
}
