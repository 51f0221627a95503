// The studio's HTTP layer: routes → ProjectStore / RunManager, errors → JSON, the embedded page.
#include <httplib.h>

#include <ATen/Parallel.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/studio/studio.h"
#include "studio/projects.h"
#include "studio/runs.h"
#include "studio/workspace.h"

using nlohmann::json;

namespace aniclipart::studio {

namespace detail {
const std::map<std::string, std::string>& embedded_assets();  // generated from src/studio/assets/
}  // namespace detail

namespace {

// An HTTP error with its status (404, 409, 413 …) and a message for the page.
struct HttpError : std::runtime_error {
  HttpError(int s, const std::string& m) : std::runtime_error(m), status(s) {}
  int status;
};

// Page developers can serve the assets from a folder instead of the copies built into the binary:
// $ANICLIPART_STUDIO_ASSETS, or the source folder when built with -DANICLIPART_STUDIO_LIVE_ASSETS=ON.
// `name` is a plain file name (the routes only match [A-Za-z0-9_.-]+ and "index.html").
bool live_asset(const std::string& name, std::string& bytes) {
  const char* env = std::getenv("ANICLIPART_STUDIO_ASSETS");
  std::string dir = env && *env ? env : "";
#ifdef ANICLIPART_STUDIO_ASSETS_DIR
  if (dir.empty()) dir = ANICLIPART_STUDIO_ASSETS_DIR;
#endif
  if (dir.empty() || name.find('/') != std::string::npos || name.rfind("..", 0) == 0) return false;
  std::error_code ec;
  const std::string path = dir + "/" + name;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  bytes = core::read_file(path);
  return true;
}

// An asset's bytes: live from the folder when one is set, else the embedded copy. False when unknown.
bool asset(const std::string& name, std::string& bytes) {
  if (live_asset(name, bytes)) return true;
  const auto& a = detail::embedded_assets();
  auto it = a.find(name);
  if (it == a.end()) return false;
  bytes = it->second;
  return true;
}

void send_json(httplib::Response& res, const json& j, int status = 200) {
  res.status = status;
  res.set_content(j.dump(), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, json{{"error", message}}, status);
}

std::string mime_of(const std::string& name) {
  auto ends = [&](const char* e) {
    const std::string s(e);
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js") || ends(".mjs")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".png")) return "image/png";
  if (ends(".json")) return "application/json";
  return "application/octet-stream";
}

// A JSON request body (an object), or HttpError 400.
json body_json(const httplib::Request& req) {
  if (req.body.empty()) return json::object();
  json j = json::parse(req.body, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw HttpError(400, "the request body must be a JSON object");
  return j;
}

std::vector<svg::Vec2> points_of(const json& a, const char* what) {
  if (!a.is_array()) throw HttpError(400, std::string(what) + " must be an array of [x, y] pairs");
  std::vector<svg::Vec2> out;
  for (const auto& p : a) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw HttpError(400, std::string(what) + " must be an array of [x, y] pairs");
    out.push_back({p[0].get<double>(), p[1].get<double>()});
  }
  return out;
}

// Messages name workspace files relative to the workspace (the page need not see the server's paths).
std::string relative_to(const std::string& root, std::string message) {
  const std::string prefix = root + "/";
  for (size_t at; (at = message.find(prefix)) != std::string::npos;) message.erase(at, prefix.size());
  return message;
}

// Runs `fn` and turns every failure into a JSON error: the server survives any request.
template <typename Fn>
void guarded(const std::string& root, httplib::Response& res, Fn&& fn) {
  try {
    fn();
  } catch (const HttpError& e) {
    send_error(res, e.status, relative_to(root, e.what()));
  } catch (const NotFound& e) {
    send_error(res, 404, relative_to(root, e.what()));
  } catch (const ModelMissing& e) {
    send_error(res, 409, e.what());
  } catch (const Error& e) {
    send_error(res, e.kind() == ErrorKind::Internal ? 500 : 400, relative_to(root, e.what()));
  } catch (const json::exception& e) {
    send_error(res, 400, std::string("bad JSON value: ") + e.what());
  } catch (const std::exception& e) {
    send_error(res, 500, relative_to(root, std::string("internal error: ") + e.what()));
  }
}

}  // namespace

struct StudioServer::Impl {
  StudioOptions options;
  Workspace workspace;
  ProjectStore projects;
  RunManager runs;
  httplib::Server http;
  std::thread thread;
  int port = 0;
  bool started = false;

  explicit Impl(const StudioOptions& o)
      : options(o), workspace(o.workspace.empty() ? throw usage_error("studio: --workspace is required") : o.workspace),
        projects(workspace), runs(workspace, projects, o) {}

  void routes();
};

void StudioServer::Impl::routes() {
  http.set_payload_max_length(options.max_upload_bytes);
  http.new_task_queue = [] { return new httplib::ThreadPool(32); };
  http.set_keep_alive_max_count(100);
  http.set_read_timeout(30, 0);
  if (options.log)
    http.set_logger([](const httplib::Request& req, const httplib::Response& res) {
      std::fprintf(stderr, "studio: %s %s -> %d\n", req.method.c_str(), req.path.c_str(), res.status);
    });
  // Errors httplib produces itself (413, 404 of unknown routes, 400 of malformed requests) get JSON too.
  http.set_error_handler([this](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 413)
      send_error(res, 413, str_cat("the request is larger than the limit of ", options.max_upload_bytes >> 20, " MiB"));
    else if (res.status == 404)
      send_error(res, 404, "no such page or API route");
    else
      send_error(res, res.status, str_cat("HTTP error ", res.status));
  });
  http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "internal error";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what += std::string(": ") + e.what();
    } catch (...) {
    }
    send_error(res, 500, what);
  });

  // ---- the page
  http.Get("/", [](const httplib::Request&, httplib::Response& res) {
    std::string bytes;
    if (!asset("index.html", bytes)) return send_error(res, 500, "the page was not built into this binary");
    res.set_header("Cache-Control", "no-cache");
    res.set_content(std::move(bytes), "text/html; charset=utf-8");
  });
  http.Get(R"(/static/([A-Za-z0-9_.-]+))", [](const httplib::Request& req, httplib::Response& res) {
    const std::string name = req.matches[1].str();
    std::string bytes;
    if (name.rfind("..", 0) == 0 || !asset(name, bytes)) return send_error(res, 404, "no such file");
    res.set_header("Cache-Control", "no-cache");
    res.set_content(std::move(bytes), mime_of(name));
  });

  // ---- status
  http.Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] {
      send_json(res, {{"version", "aniclipart studio 1"}, {"workspace", workspace.root().string()},
                      {"model", runs.model_status()}});
    });
  });

  // ---- projects
  http.Post("/api/projects", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] {
      const std::string name = req.has_param("name") ? req.get_param_value("name") : "clipart";
      send_json(res, projects.create(req.body, name), 201);
    });
  });
  http.Post("/api/projects/example", [this](const httplib::Request&, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] {
      const auto& a = detail::embedded_assets();
      auto it = a.find("dancer.svg");
      if (it == a.end()) throw HttpError(500, "the example was not built into this binary");
      send_json(res, projects.create(it->second, "dancer.svg"), 201);  // always the built-in example
    });
  });
  http.Get("/api/projects", [this](const httplib::Request&, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] { send_json(res, projects.list()); });
  });
  http.Get(R"(/api/projects/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] { send_json(res, projects.view(req.matches[1].str())); });
  });
  http.Get(R"(/api/projects/([^/]+)/source)", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] {
      std::string type;
      std::string bytes = projects.source(req.matches[1].str(), type);
      res.set_content(std::move(bytes), type);
    });
  });
  http.Post(R"(/api/projects/([^/]+)/rig)", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] {
      const std::string id = req.matches[1].str();
      const json b = body_json(req);
      RigSettings s;
      const json current = projects.view(id).at("settings");
      s.rig_template = b.value("template", current.value("template", s.rig_template));
      s.max_area = b.value("max_area", current.value("max_area", s.max_area));
      s.min_angle = b.value("min_angle", current.value("min_angle", s.min_angle));
      s.rho = b.value("rho", current.value("rho", s.rho));
      std::optional<EditedRig> edited;
      if (b.contains("keypoints")) {
        EditedRig e;
        e.keypoints = points_of(b.at("keypoints"), "keypoints");
        if (b.contains("bones")) {
          if (!b.at("bones").is_array()) throw HttpError(400, "bones must be an array of [i, j] pairs");
          for (const auto& p : b.at("bones")) {
            if (!p.is_array() || p.size() != 2 || !p[0].is_number_integer() || !p[1].is_number_integer())
              throw HttpError(400, "bones must be an array of [i, j] pairs");
            e.bones.push_back({p[0].get<int>(), p[1].get<int>()});
          }
        }
        if (b.contains("names")) {
          for (const auto& n : b.at("names")) e.names.push_back(n.is_string() ? n.get<std::string>() : "");
          if (std::all_of(e.names.begin(), e.names.end(), [](const std::string& n) { return n.empty(); }))
            e.names.clear();
        }
        edited = std::move(e);
      }
      send_json(res, projects.rig(id, s, edited));
    });
  });
  http.Get(R"(/api/projects/([^/]+)/rig\.json)", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] {
      const std::string id = req.matches[1].str();
      res.set_content(projects.rig_json(id), "application/json");
      res.set_header("Content-Disposition", "attachment; filename=\"" + id + "_rig.json\"");
    });
  });
  http.Put(R"(/api/projects/([^/]+)/rig\.json)", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] { send_json(res, projects.put_rig_json(req.matches[1].str(), req.body)); });
  });
  http.Post(R"(/api/projects/([^/]+)/pose)", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] {
      const json b = body_json(req);
      if (!b.contains("keypoints")) throw HttpError(400, "pose needs keypoints: [[x, y], …], one per rig keypoint");
      send_json(res, projects.pose(req.matches[1].str(), points_of(b.at("keypoints"), "keypoints"),
                                   b.value("method", std::string("arap"))));
    });
  });

  // ---- runs
  http.Post("/api/runs", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] { send_json(res, runs.start(body_json(req)), 202); });
  });
  http.Get("/api/runs", [this](const httplib::Request&, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] { send_json(res, runs.list()); });
  });
  http.Get(R"(/api/runs/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] { send_json(res, runs.view(req.matches[1].str())); });
  });
  http.Post(R"(/api/runs/([^/]+)/stop)", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] { send_json(res, runs.stop(req.matches[1].str())); });
  });
  http.Post(R"(/api/runs/([^/]+)/resume)", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] { send_json(res, runs.resume(req.matches[1].str())); });
  });
  http.Get(R"(/api/runs/([^/]+)/preview\.gif)", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] {
      const std::string p = runs.preview_path(req.matches[1].str());
      if (p.empty()) throw HttpError(404, "no preview yet");
      res.set_header("Cache-Control", "no-store");
      res.set_content(core::read_file(p), "image/gif");
    });
  });
  http.Get(R"(/api/runs/([^/]+)/anim\.json)", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] { res.set_content(core::read_file(runs.anim_path(req.matches[1].str())), "application/json"); });
  });
  http.Get(R"(/api/runs/([^/]+)/export/([a-z0-9-]+))", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(workspace.root().string(), res, [&] {
      const RunManager::Export e = runs.exported(req.matches[1].str(), req.matches[2].str());
      // The HTML player is shown inline (an <iframe> plays it); everything else downloads.
      const bool inline_html = req.matches[2].str() == "html" && !req.has_param("download");
      if (!inline_html) res.set_header("Content-Disposition", "attachment; filename=\"" + e.filename + "\"");
      res.set_content(core::read_file(e.path), e.content_type);
    });
  });
  http.Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    struct Stream {
      uint64_t last = 0;
      bool first = true;
    };
    auto state = std::make_shared<Stream>();
    res.set_chunked_content_provider("text/event-stream", [this, state](size_t, httplib::DataSink& sink) {
      if (runs.shutting_down()) {
        sink.done();
        return false;
      }
      std::string out;
      // The first chunk at once (every run's state, or nothing yet); then wait up to 3 s for news.
      state->last = runs.wait_events(state->last, out, std::chrono::milliseconds(state->first ? 0 : 3000));
      if (state->first) out += ": connected\n\n";
      state->first = false;
      if (out.empty()) out = ": keepalive\n\n";
      if (!sink.is_writable() || !sink.write(out.data(), out.size())) return false;
      return true;
    });
  });
}

StudioServer::StudioServer(const StudioOptions& options) : impl_(std::make_unique<Impl>(options)) { impl_->routes(); }

StudioServer::~StudioServer() { stop(); }

int StudioServer::start() {
  if (impl_->started) return impl_->port;
  Impl& m = *impl_;
  m.port = m.options.port == 0 ? m.http.bind_to_any_port(m.options.host) : (m.http.bind_to_port(m.options.host, m.options.port) ? m.options.port : -1);
  if (m.port <= 0)
    throw usage_error(str_cat("studio: cannot listen on ", m.options.host, ":", m.options.port,
                              " (in use, or not an address of this machine); pick another --port or --host"));
  m.thread = std::thread([&m] { m.http.listen_after_bind(); });
  m.started = true;
  return m.port;
}

void StudioServer::stop() {
  if (!impl_) return;
  impl_->runs.shutdown();
  if (impl_->started) {
    impl_->http.stop();
    if (impl_->thread.joinable()) impl_->thread.join();
    impl_->started = false;
  }
}

std::string StudioServer::url() const {
  return str_cat("http://", impl_->options.host, ":", impl_->port, "/");
}

}  // namespace aniclipart::studio
