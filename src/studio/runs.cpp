#include "studio/runs.h"

#include <zip.h>

#include <algorithm>
#include <cmath>
#include <ctime>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/export_animation.h"
#include "aniclipart/anim/playback.h"
#include "aniclipart/animate/animate_options.h"
#include "aniclipart/animate/optimize.h"
#include "aniclipart/animate/run.h"
#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace aniclipart::studio {

namespace {

constexpr size_t kHistory = 512;   // events kept for SSE clients that fall behind
constexpr int64_t kMaxSteps = 20000, kMaxFrames = 128;

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// The newest previews/step_NNNN.gif of a run folder ("" when none).
std::string latest_preview(const fs::path& dir) {
  std::string best;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "previews", ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("step_", 0) == 0 && e.path().extension() == ".gif" && e.path().string() > best) best = e.path().string();
  }
  return best;
}

// Zips every file of `folder` (flat) into `zip_path` atomically.
void zip_folder(const fs::path& folder, const std::string& zip_path) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  core::write_via_temp(zip_path, [&](const std::string& tmp) {
    int err = 0;
    zip_t* z = zip_open(tmp.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
    if (!z) throw input_error(zip_path, "cannot create the zip file");
    for (const auto& f : files) {
      zip_source_t* src = zip_source_file(z, f.c_str(), 0, -1);
      if (!src || zip_file_add(z, f.filename().c_str(), src, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
        if (src) zip_source_free(src);
        zip_discard(z);
        throw input_error(zip_path, "cannot add " + f.filename().string() + " to the zip file");
      }
    }
    if (zip_close(z) != 0) {
      zip_discard(z);
      throw input_error(zip_path, "cannot write the zip file");
    }
  });
}

std::string content_type_of(anim::ExportFormat f) {
  switch (f) {
    case anim::ExportFormat::Gif: return "image/gif";
    case anim::ExportFormat::Mp4: return "video/mp4";
    case anim::ExportFormat::Webp: return "image/webp";
    case anim::ExportFormat::PngSequence: return "application/zip";
    case anim::ExportFormat::SpriteSheet: return "image/png";
    case anim::ExportFormat::AnimatedSvg: return "image/svg+xml";
    case anim::ExportFormat::FrameSvgs: return "application/zip";
    case anim::ExportFormat::Lottie: return "application/json";
    case anim::ExportFormat::DotLottie: return "application/zip";
    case anim::ExportFormat::Html: return "text/html; charset=utf-8";
  }
  return "application/octet-stream";
}

// AnimateOptions from a run request; every field but project and prompt optional.
animate::AnimateOptions options_from_request(const json& r, const StudioOptions& s) {
  animate::AnimateOptions o;
  o.prompt = r.value("prompt", std::string());
  if (o.prompt.size() > 2000) throw usage_error("prompt: at most 2000 characters");
  o.negative_prompt = r.value("negative_prompt", std::string());
  o.frames = r.value("frames", o.frames);
  o.steps = r.value("steps", o.steps);
  o.seed = r.value("seed", o.seed);
  o.loop_count = r.value("loop_count", o.loop_count);
  o.render_size = r.value("render_size", o.render_size);
  o.fps = r.value("fps", o.fps);
  o.deformation = r.value("deformation", o.deformation);
  o.skeleton = r.value("skeleton", o.skeleton);
  o.augment = r.value("augment", o.augment);
  o.mlp = r.value("mlp", o.mlp);
  o.inter_dim = r.value("inter_dim", o.inter_dim);
  animate::parse_trajectory_spec(r.value("trajectory", std::string("bezier:3")), o);
  o.loss = animate::parse_loss(r.value("loss", std::string("video-sds")));
  if (o.loss == animate::LossKind::ImageSDS) {
    o.guidance_scale = animate::kImageSDSGuidance;
    o.t_min = animate::kImageSDSTMin, o.t_max = animate::kImageSDSTMax;
    o.image_sds_size = r.value("image_sds_size", o.image_sds_size);
  }
  o.guidance_scale = r.value("guidance", o.guidance_scale);
  o.model = s.model, o.image_model = s.image_model, o.xclip_model = s.xclip_model;
  o.formats = {"gif"};
  o.preview_every = r.value("preview_every", std::max<int64_t>(1, o.steps / 10));
  o.checkpoint_every = r.value("checkpoint_every", o.checkpoint_every);
  if (o.steps > kMaxSteps) throw usage_error(str_cat("steps: at most ", kMaxSteps));
  if (o.frames > kMaxFrames) throw usage_error(str_cat("frames: at most ", kMaxFrames));
  if (o.render_size > 1024) throw usage_error("render_size: at most 1024");
  animate::validate_options(o);
  return o;
}

}  // namespace

struct RunManager::Run {
  std::string id, project, prompt, status = "queued", error, created;
  int64_t step = 0, steps = 0;
  double loss = 0, eta_s = -1;
  json settings;            // the request's options, as given
  std::string config;       // animate options (options_to_json) used to start it
  std::atomic<bool> stop_requested{false};
  std::chrono::steady_clock::time_point started;
  int64_t step_at_start = 0;
};

RunManager::RunManager(const Workspace& workspace, ProjectStore& projects, const StudioOptions& options)
    : ws_(workspace), projects_(projects), options_(options) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(ws_.runs_root(), ec)) {
    const std::string id = e.path().filename().string();
    if (!valid_id(id, 'r') || !is_file(e.path() / "studio.json")) continue;
    try {
      const json j = json::parse(core::read_file((e.path() / "studio.json").string()));
      auto run = std::make_unique<Run>();
      run->id = id;
      run->project = j.value("project", "");
      run->prompt = j.value("prompt", "");
      run->status = j.value("status", "stopped");
      run->error = j.value("error", "");
      run->created = j.value("created", "");
      run->step = j.value("step", int64_t{0});
      run->steps = j.value("steps", int64_t{0});
      run->loss = j.value("loss", 0.0);
      run->settings = j.value("settings", json::object());
      run->config = j.value("config", "");
      // A run cut off by the last shutdown can be resumed from its checkpoint.
      if (run->status == "running" || run->status == "queued" || run->status == "stopping") run->status = "stopped";
      runs_[id] = std::move(run);
    } catch (const std::exception&) {
      continue;
    }
  }
  worker_ = std::thread([this] { worker(); });
}

RunManager::~RunManager() {
  shutdown();
  if (worker_.joinable()) worker_.join();
}

void RunManager::shutdown() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    shutdown_ = true;
    for (auto& [id, run] : runs_) run->stop_requested = true;
  }
  queue_cv_.notify_all();
  events_cv_.notify_all();
}

RunManager::Run& RunManager::find(const std::string& id) const {
  if (!valid_id(id, 'r')) throw NotFound("no run " + display_name(id.substr(0, 40)));
  auto it = runs_.find(id);
  if (it == runs_.end()) throw NotFound("no run " + id);
  return *it->second;
}

json RunManager::run_view(const Run& r) const {
  const fs::path dir = ws_.run_dir(r.id);
  json v{{"id", r.id},
         {"project", r.project},
         {"prompt", r.prompt},
         {"status", r.status},
         {"step", r.step},
         {"steps", r.steps},
         {"loss", std::isfinite(r.loss) ? r.loss : 0.0},
         {"eta_s", r.eta_s},
         {"has_preview", !latest_preview(dir).empty()},
         {"has_anim", is_file(dir / "anim.json")},
         {"created", r.created},
         {"settings", r.settings}};
  if (!r.error.empty()) v["error"] = r.error;
  return v;
}

void RunManager::save(const Run& r) const {
  json j = run_view(r);
  j["format"] = "aniclipart-studio-run";
  j["config"] = r.config;
  core::write_file_atomic((ws_.run_dir(r.id) / "studio.json").string(), j.dump(2) + "\n");
}

void RunManager::publish(const Run& r) {
  events_.emplace_back(++seq_, "event: run\ndata: " + run_view(r).dump() + "\n\n");
  while (events_.size() > kHistory) events_.pop_front();
  events_cv_.notify_all();
}

json RunManager::model_status() const {
  try {
    animate::require_t2v_model(options_.model);
    return {{"ok", true}, {"message", ""}};
  } catch (const Error& e) {
    return {{"ok", false}, {"message", e.what()}};
  }
}

json RunManager::start(const json& request) {
  if (!request.is_object()) throw usage_error("the run request must be a JSON object");
  const std::string project = request.value("project", std::string());
  if (request.value("loss", std::string()) == "xclip" && options_.xclip_model.empty())
    throw ModelMissing("--loss xclip needs an X-CLIP model: start the studio with --xclip DIR");
  animate::AnimateOptions o = options_from_request(request, options_);
  o.input = projects_.source_path(project);  // NotFound for unknown projects
  o.rig.rig = projects_.rig_path(project);
  try {
    if (o.loss == animate::LossKind::VideoSDS) animate::require_t2v_model(o.model);
    if (o.loss == animate::LossKind::ImageSDS) animate::require_image_model(o.image_model);
  } catch (const Error& e) {
    throw ModelMissing(e.what());
  }
  auto run = std::make_unique<Run>();
  run->id = new_id('r');
  run->project = project;
  run->prompt = o.prompt;
  run->steps = o.steps;
  run->created = now_iso();
  run->settings = request;
  run->settings.erase("project");
  run->config = animate::options_to_json(o);
  std::error_code ec;
  fs::create_directories(ws_.run_dir(run->id), ec);
  if (ec) throw input_error(ws_.run_dir(run->id).string(), "cannot create the run folder: " + ec.message());
  std::lock_guard<std::mutex> lock(mu_);
  if (shutdown_) throw usage_error("the studio is shutting down");
  Run& r = *run;
  runs_[r.id] = std::move(run);
  queue_.push_back(r.id);
  save(r);
  publish(r);
  queue_cv_.notify_all();
  return run_view(r);
}

json RunManager::list() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<const Run*> all;
  for (const auto& [id, r] : runs_) all.push_back(r.get());
  std::sort(all.begin(), all.end(),
            [](const Run* a, const Run* b) { return a->created != b->created ? a->created > b->created : a->id < b->id; });
  json out = json::array();
  for (const Run* r : all) out.push_back(run_view(*r));
  return {{"runs", std::move(out)}};
}

json RunManager::view(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  return run_view(find(id));
}

json RunManager::stop(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Run& r = find(id);
  if (r.status == "queued") {
    queue_.erase(std::remove(queue_.begin(), queue_.end(), id), queue_.end());
    r.status = "stopped";
  } else if (r.status == "running") {
    r.stop_requested = true;
    r.status = "stopping";
  } else if (r.status != "stopping") {
    throw usage_error("run " + id + " is " + r.status + ": only a queued or running run can be stopped");
  }
  save(r);
  publish(r);
  return run_view(r);
}

json RunManager::resume(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  Run& r = find(id);
  if (r.status != "stopped" && r.status != "failed")
    throw usage_error("run " + id + " is " + r.status + ": only a stopped or failed run can be resumed");
  if (shutdown_) throw usage_error("the studio is shutting down");
  r.status = "queued";
  r.error.clear();
  r.stop_requested = false;
  queue_.push_back(id);
  save(r);
  publish(r);
  queue_cv_.notify_all();
  return run_view(r);
}

std::string RunManager::preview_path(const std::string& id) const {
  {
    std::lock_guard<std::mutex> lock(mu_);
    find(id);
  }
  return latest_preview(ws_.run_dir(id));
}

std::string RunManager::anim_path(const std::string& id) const {
  {
    std::lock_guard<std::mutex> lock(mu_);
    find(id);
  }
  const fs::path p = ws_.run_dir(id) / "anim.json";
  if (!is_file(p)) throw NotFound("run " + id + " has no animation yet (it is written when the run stops or ends)");
  return p.string();
}

RunManager::Export RunManager::exported(const std::string& id, const std::string& format) {
  const std::string anim_file = anim_path(id);
  const anim::ExportFormat f = anim::parse_export_format(format);  // usage_error listing the names
  std::string name = animate::output_name(format);
  const bool folder = !name.empty() && name.back() == '/';
  if (folder) name = name.substr(0, name.size() - 1) + ".zip";
  const fs::path dir = ws_.run_dir(id) / "exports";
  const fs::path out = dir / name;
  std::lock_guard<std::mutex> lock(export_mu_);
  std::error_code ec;
  const bool fresh = is_file(out) && fs::last_write_time(out, ec) >= fs::last_write_time(anim_file, ec);
  if (!fresh) {
    fs::create_directories(dir, ec);
    const anim::BakedAnimation pb = anim::bake(anim::read_animation(anim_file), anim_file);
    if (folder) {
      const fs::path tmp = dir / (name + ".parts");
      fs::remove_all(tmp, ec);
      fs::create_directories(tmp, ec);
      anim::export_animation(pb, tmp.string(), f, anim::ExportOptions{});
      zip_folder(tmp, out.string());
      fs::remove_all(tmp, ec);
    } else {
      anim::export_animation(pb, out.string(), f, anim::ExportOptions{});
    }
  }
  return {out.string(), id + "_" + name, content_type_of(f)};
}

uint64_t RunManager::wait_events(uint64_t since, std::string& out, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mu_);
  events_cv_.wait_for(lock, timeout, [&] { return shutdown_ || seq_ > since; });
  if (seq_ <= since) return seq_;
  if (since == 0 || events_.empty() || events_.front().first > since + 1) {
    // A new client, or one too far behind: every run's current state.
    for (const auto& [id, r] : runs_) out += "event: run\ndata: " + run_view(*r).dump() + "\n\n";
    return seq_;
  }
  for (const auto& [s, text] : events_)
    if (s > since) out += text;
  return seq_;
}

void RunManager::worker() {
  while (true) {
    Run* run = nullptr;
    {
      std::unique_lock<std::mutex> lock(mu_);
      queue_cv_.wait(lock, [&] { return shutdown_ || !queue_.empty(); });
      if (shutdown_) return;
      run = runs_.at(queue_.front()).get();
      queue_.pop_front();
      run->status = "running";
      run->started = std::chrono::steady_clock::now();
      run->step_at_start = run->step;
      save(*run);
      publish(*run);
    }
    execute(*run);
  }
}

void RunManager::execute(Run& run) {
  const fs::path dir = ws_.run_dir(run.id);
  animate::RunControl control;
  control.progress = false;
  control.handle_signals = false;  // the studio command owns SIGINT/SIGTERM (server.stop() stops the run)
  control.models = &models_;       // one model load serves every run
  control.should_stop = [&] { return run.stop_requested.load() || shutdown_.load(); };
  control.on_step = [&](const animate::StepReport& r, const animate::AnimationOptimizer&) {
    std::lock_guard<std::mutex> lock(mu_);
    run.step = r.step + 1;
    run.loss = r.loss;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - run.started).count();
    const int64_t done = run.step - run.step_at_start;
    run.eta_s = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(run.steps - run.step) : -1;
    publish(run);
  };
  std::string status, error;
  try {
    animate::RunResult res;
    if (is_file(dir / "config.json")) {
      res = animate::resume_run(dir.string(), control);
    } else {
      const animate::AnimateOptions o = animate::options_from_json(run.config, (dir / "studio.json").string());
      res = animate::start_run(o, dir.string(), control);
    }
    status = res.complete ? "done" : "stopped";
  } catch (const std::exception& e) {
    status = "failed";
    error = e.what();
  }
  std::lock_guard<std::mutex> lock(mu_);
  run.status = status;
  run.error = error;
  run.eta_s = status == "done" ? 0 : -1;
  if (status == "done") run.step = run.steps;
  try {
    save(run);
  } catch (const std::exception&) {
  }
  publish(run);
  if (options_.log) std::fprintf(stderr, "studio: run %s %s%s%s\n", run.id.c_str(), status.c_str(), error.empty() ? "" : ": ", error.c_str());
}

}  // namespace aniclipart::studio
