// The optimisation loop: parameterisation, forward, losses, Adam with the official schedule,
// checkpoints.
#include "aniclipart/animate/optimize.h"

#include <cstdio>
#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <nlohmann/json.hpp>
#include <torch/optim/adam.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "aniclipart/animate/lr_schedule.h"
#include "aniclipart/animate/point_mlp.h"
#include "aniclipart/animate/skeleton_loss.h"
#include "aniclipart/anim/animation_tensors.h"
#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/models/io/safetensors.h"
#include "aniclipart/motion/bezier.h"
#include "aniclipart/motion/schedule_tensors.h"
#include "aniclipart/motion/trajectories.h"
#include "aniclipart/raster/rasterize.h"
#include "aniclipart/raster/render.h"
#include "aniclipart/raster/warp_texture.h"

namespace aniclipart::animate {
namespace {

uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Seed tags outside the step range for the initialisation streams.
constexpr uint64_t kMlpInitTag = 0xA11C11A7ULL << 32;

enum class ParamKind { Bezier, Poses, Points };

std::string key_of(const at::Tensor& t) { return c10::guts::to_string(t.unsafeGetTensorImpl()); }

}  // namespace

uint64_t step_seed(uint64_t seed, uint64_t step) { return splitmix64(splitmix64(seed) ^ splitmix64(step + 1)); }

at::Generator make_cpu_generator(uint64_t seed) { return at::make_generator<at::CPUGeneratorImpl>(seed); }

AnimateProblem make_problem(const anim::RiggedClipart& rigged, const AnimateOptions& o, const std::string& file) {
  AnimateProblem p;
  p.rigged = rigged;
  p.method = anim::parse_deform_method(o.deformation);
  if (p.method != anim::DeformMethod::None) p.deformer = anim::make_deformer(rigged, p.method, o.handle_weight, file);
  raster::RenderOptions ro;
  ro.width = ro.height = static_cast<int>(o.render_size);
  p.scale_x = static_cast<double>(o.render_size) / rigged.rig.width;
  p.scale_y = static_cast<double>(o.render_size) / rigged.rig.height;
  p.schedule = motion::loop_schedule(o.frames, o.loop_count);
  p.pose_times = motion::pose_times_tensor(p.schedule, at::TensorOptions().dtype(at::kDouble));
  p.rest_keypoints = anim::rest_keypoints(rigged.rig);
  p.bones = rigged.rig.bones;
  if (rig::is_bitmap_rig(rigged.rig)) {
    if (p.method == anim::DeformMethod::None)
      throw input_error(file, "deformation \"none\" moves path points, and a bitmap (PNG) clipart has none: "
                              "use arap or lbs");
    if (std::abs(p.scale_x - p.scale_y) > 1e-12)
      throw input_error(file, "a bitmap rig needs a square canvas to render at --render-size");
    p.bitmap = true;
    p.bitmap_mesh = rig::bitmap_mesh(rigged.rig, at::kFloat, p.scale_x);
    p.rest_points = p.bitmap_mesh.rest_vertices;
    return p;
  }
  ro.view = svg::Affine{p.scale_x, 0, 0, p.scale_y, 0, 0};
  p.layout = raster::make_layout(rigged.scene, ro);
  p.colors = raster::layer_colors(rigged.scene, p.layout, at::kFloat);
  if (!rigged.scene.filters.empty()) {
    p.filtered = true;
    p.stages = raster::make_filtered_layout(rigged.scene, ro);
    for (const std::string& w : p.stages.warnings) std::fprintf(stderr, "aniclipart: warning: %s\n", w.c_str());
  }
  p.rest_points = anim::rest_scene_points(rigged);
  ANICLIPART_CHECK(p.rest_points.size(0) == p.layout.point_count, "bound scene has ", p.rest_points.size(0),
                   " points but its layout ", p.layout.point_count);
  return p;
}

at::Tensor render_poses(const AnimateProblem& p, const at::Tensor& scene_points) {
  if (p.bitmap) {
    const rig::BitmapMesh& b = p.bitmap_mesh;
    ANICLIPART_CHECK(scene_points.dim() == 3 && scene_points.size(2) == 2 &&
                         scene_points.size(1) == b.rest_vertices.size(0),
                     "mesh vertices must be #Q by ", b.rest_vertices.size(0), " by 2, got ", scene_points.sizes());
    // On the GPU with the CUDA kernels (the texture travels each step: a few MB), else on the CPU.
    const at::Device device =
        scene_points.is_cuda() && raster::has_cuda_kernels() ? scene_points.device() : at::Device(at::kCPU);
    const at::Tensor rgba =
        raster::warp_texture(b.texture.to(device), b.rest_vertices.to(device), b.faces.to(device),
                             scene_points.to(device, at::kFloat).contiguous(), b.options);
    return rgba.narrow(3, 0, 3) + (1.0 - rgba.narrow(3, 3, 1));
  }
  ANICLIPART_CHECK(scene_points.dim() == 3 && scene_points.size(2) == 2 && scene_points.size(1) == p.layout.point_count,
                   "scene points must be #Q by ", p.layout.point_count, " by 2, got ", scene_points.sizes());
  const at::Tensor scale = at::tensor({p.scale_x, p.scale_y}, scene_points.options());
  // CUDA points render on their GPU when this build has the CUDA rasterizer, else on the CPU.
  const bool on_gpu = scene_points.is_cuda() && raster::has_cuda_kernels();
  const at::Device device = on_gpu ? scene_points.device() : at::Device(at::kCPU);
  const at::Tensor pts = (scene_points * scale).to(device, at::kFloat).contiguous();
  const at::Tensor rgba = p.filtered ? raster::rasterize_filtered(p.stages, pts)
                                     : raster::rasterize(p.layout, pts, p.colors.to(device));  // Q, R, R, 4 premultiplied
  return rgba.narrow(3, 0, 3) + (1.0 - rgba.narrow(3, 3, 1));
}

struct AnimationOptimizer::Impl {
  const AnimateProblem& problem;
  AnimateOptions options;
  ParamKind kind = ParamKind::Bezier;
  int64_t rows = 0, cols = 0;  // value reshaped to (rows, cols, 2): Bezier (K, n+1), Poses (Q, K), Points (Q, P)
  at::Tensor base;             // M by 2 float64 initial points
  at::Tensor pinned;           // M by 1 bool
  std::optional<PointMLP> mlp;
  at::Tensor direct;           // M by 2 float64 leaf (no MLP)
  std::vector<std::pair<std::string, at::Tensor>> named;  // optimised tensors
  std::unique_ptr<torch::optim::Adam> adam;
  LRSchedule schedule;
  double base_lr = 0;

  Impl(const AnimateProblem& p, const AnimateOptions& o) : problem(p), options(o) {}

  // M by 2 float64 current points; `gen` nullopt = evaluation (no dropout).
  at::Tensor value(c10::optional<at::Generator> gen) const {
    if (mlp) {
      const at::Tensor delta = mlp->forward(gen).to(at::kDouble);
      return at::where(pinned, base, base + delta);
    }
    return at::where(pinned, base, direct);
  }

  at::Tensor keypoints_from(const at::Tensor& v) const {
    const at::Tensor shaped = v.reshape({rows, cols, 2});
    if (kind == ParamKind::Bezier) return motion::sample_bezier(shaped, problem.pose_times);
    return shaped;  // Poses
  }

  at::Tensor scene_points_from(const at::Tensor& v, at::Tensor* keypoints) const {
    if (kind == ParamKind::Points) return v.reshape({rows, cols, 2});
    const at::Tensor kp = keypoints_from(v);
    if (keypoints) *keypoints = kp;
    if (problem.bitmap) return anim::deform_layers(problem.deformer, kp).at(0);  // the mesh carries the texture
    return anim::deform_scene_points(problem.deformer, kp);
  }
};

AnimationOptimizer::AnimationOptimizer(const AnimateProblem& p, const AnimateOptions& o)
    : impl_(std::make_unique<Impl>(p, o)) {
  validate_options(o);
  Impl& m = *impl_;
  const int64_t k = p.rest_keypoints.size(0), q = p.schedule.num_poses, np = p.rest_points.size(0);
  std::vector<int64_t> pin_rows;
  if (p.method == anim::DeformMethod::None) {
    m.kind = ParamKind::Points;
    m.rows = q;
    m.cols = np;
    m.base = p.rest_points.unsqueeze(0).expand({q, np, 2}).reshape({q * np, 2}).clone();
    if (o.pin_start)
      for (int64_t i = 0; i < np; ++i) pin_rows.push_back(i);
  } else if (o.trajectory == TrajectoryMode::PerFrame) {
    m.kind = ParamKind::Poses;
    m.rows = q;
    m.cols = k;
    m.base = p.rest_keypoints.unsqueeze(0).expand({q, k, 2}).reshape({q * k, 2}).clone();
    if (o.pin_start)
      for (int64_t i = 0; i < k; ++i) pin_rows.push_back(i);
  } else {
    m.kind = ParamKind::Bezier;
    motion::TrajectoryInit ti;
    ti.order = o.order;
    ti.radius = o.bezier_radius;
    ti.pin_start = o.pin_start;
    ti.seed = o.seed;
    const motion::BezierTrajectories tr =
        motion::init_trajectories(p.rest_keypoints, p.rigged.rig.width, p.rigged.rig.height, ti);
    m.rows = k;
    m.cols = o.order + 1;
    m.base = tr.control_points.detach().to(at::kDouble).reshape({k * (o.order + 1), 2}).clone();
    if (o.pin_start)
      for (int64_t i = 0; i < k; ++i) pin_rows.push_back(i * (o.order + 1));
  }
  at::Tensor pin = at::zeros({m.base.size(0), 1}, at::kBool);
  for (int64_t r : pin_rows) pin[r][0].fill_(true);
  m.pinned = pin;
  // The deformation-free baseline optimises the points directly (an MLP over Q·P points would need a
  // Q·P·h by h projection, ~10⁸ weights for a typical clipart).
  if (o.mlp && m.kind != ParamKind::Points) {
    PointMLPOptions mo;
    mo.hidden = o.inter_dim;
    mo.normalize_input = o.normalize_input;
    mo.dropout = o.mlp_dropout;
    m.mlp.emplace(m.base, mo, make_cpu_generator(step_seed(o.seed, kMlpInitTag)));
    for (const auto& np2 : m.mlp->named_parameters()) m.named.emplace_back("mlp." + np2.first, np2.second);
  } else {
    m.direct = m.base.clone().set_requires_grad(true);
    m.named.emplace_back("points", m.direct);
  }
  std::vector<at::Tensor> params;
  for (const auto& e : m.named) params.push_back(e.second);
  m.base_lr = effective_lr(o);
  m.schedule.lr_init = o.lr_init;
  m.schedule.lr_final = o.lr_final;
  m.schedule.delay_mult = o.lr_delay_mult;
  m.schedule.delay_steps = o.lr_delay_steps;
  m.schedule.num_iter = o.steps;
  m.schedule.constant = o.const_lr;
  const AdamSettings as;
  m.adam = std::make_unique<torch::optim::Adam>(
      params, torch::optim::AdamOptions(m.base_lr).betas({as.beta1, as.beta2}).eps(as.eps).weight_decay(0));
}

AnimationOptimizer::~AnimationOptimizer() = default;

std::vector<at::Tensor> AnimationOptimizer::parameters() const {
  std::vector<at::Tensor> out;
  for (const auto& e : impl_->named) out.push_back(e.second);
  return out;
}

StepReport AnimationOptimizer::step(const GuidanceFn& guidance) {
  Impl& m = *impl_;
  const AnimateOptions& o = m.options;
  StepReport rep;
  rep.step = next_step_;
  rep.lr = m.base_lr * lr_factor(m.schedule, next_step_);
  for (auto& group : m.adam->param_groups())
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(rep.lr);
  m.adam->zero_grad();
  at::Generator gen = make_cpu_generator(step_seed(o.seed, static_cast<uint64_t>(next_step_)));
  const at::Tensor v = m.value(gen);
  at::Tensor keypoints;
  const at::Tensor points = m.scene_points_from(v, &keypoints);
  // With --device cuda and a build with the CUDA kernels the poses render (vector) or warp (bitmap) on
  // the GPU, where the guidance needs the frames anyway (trajectories, MLP and ARAP stay on the CPU).
  const bool gpu_render = o.device == "cuda" && raster::has_cuda_kernels();
  const at::Tensor poses_rgb = render_poses(m.problem, gpu_render ? points.to(at::kCUDA) : points);
  const at::Tensor frames = motion::expand_to_frames(poses_rgb, m.problem.schedule);
  const GuidanceTerms g = guidance(frames, gen);
  ANICLIPART_CHECK(g.loss.defined() && g.loss.numel() == 1, "the guidance returned no scalar loss");
  at::Tensor total = g.loss.reshape({}).to(at::kCPU, at::kDouble);
  rep.guidance = total.item<double>();
  if (o.skeleton && keypoints.defined() && !m.problem.bones.empty() && o.skeleton_weight > 0) {
    const at::Tensor sk = skeleton_loss(keypoints, m.problem.rest_keypoints, m.problem.bones);
    rep.skeleton = sk.item<double>();
    total = total + o.skeleton_weight * sk;
  }
  rep.loss = total.item<double>();
  if (!std::isfinite(rep.loss))
    throw Error(ErrorKind::Internal, str_cat("step ", next_step_, ": the loss is not finite (", rep.loss, ")"));
  total.backward();
  double gsq = 0;
  for (const auto& e : m.named)
    if (e.second.grad().defined()) gsq += e.second.grad().to(at::kDouble).pow(2).sum().item<double>();
  rep.param_grad_norm = std::sqrt(gsq);
  rep.t = g.t;
  rep.grad_norm = g.grad_norm;
  m.adam->step();
  ++next_step_;
  return rep;
}

at::Tensor AnimationOptimizer::current_pose_keypoints() const {
  at::NoGradGuard ng;
  if (impl_->kind == ParamKind::Points) return at::Tensor();
  return impl_->keypoints_from(impl_->value(c10::nullopt)).contiguous();
}

at::Tensor AnimationOptimizer::current_scene_points() const {
  at::NoGradGuard ng;
  return impl_->scene_points_from(impl_->value(c10::nullopt), nullptr).contiguous();
}

anim::Animation AnimationOptimizer::animation(const std::string& settings_json) const {
  at::NoGradGuard ng;
  const Impl& m = *impl_;
  anim::Animation a;
  a.width = m.problem.rigged.rig.width;
  a.height = m.problem.rigged.rig.height;
  a.frames = m.options.frames;
  a.fps = m.options.fps;
  a.loop_count = m.options.loop_count;
  a.background = svg::Rgba{1, 1, 1, 1};
  a.deformation = m.problem.method;
  a.handle_weight = m.options.handle_weight;
  a.pin_start = m.options.pin_start;
  const at::Tensor v = m.value(c10::nullopt).reshape({m.rows, m.cols, 2}).contiguous().clone();
  a.kind = m.kind == ParamKind::Bezier  ? anim::TrajectoryKind::Bezier
           : m.kind == ParamKind::Poses ? anim::TrajectoryKind::Poses
                                        : anim::TrajectoryKind::Points;
  a.trajectory = anim::trajectory_from_tensor(v);
  a.rig_json = m.problem.rigged.rig_json;
  a.settings_json = settings_json;
  return a;
}

void AnimationOptimizer::save_checkpoint(const std::string& dir) const {
  const Impl& m = *impl_;
  std::vector<std::pair<std::string, at::Tensor>> tensors;
  nlohmann::json adam_steps = nlohmann::json::object();
  for (const auto& e : m.named) {
    tensors.emplace_back("param." + e.first, e.second.detach());
    const auto it = m.adam->state().find(key_of(e.second));
    if (it == m.adam->state().end()) continue;
    const auto& st = static_cast<const torch::optim::AdamParamState&>(*it->second);
    tensors.emplace_back("adam." + e.first + ".exp_avg", st.exp_avg());
    tensors.emplace_back("adam." + e.first + ".exp_avg_sq", st.exp_avg_sq());
    adam_steps[e.first] = st.step();
    tensors.emplace_back("adam." + e.first + ".step", at::scalar_tensor(static_cast<int64_t>(st.step()), at::kLong));
  }
  tensors.emplace_back("base", m.base);
  tensors.emplace_back("next_step", at::scalar_tensor(next_step_, at::kLong));
  nlohmann::json j;
  j["format"] = "aniclipart-animate-checkpoint";
  j["version"] = 1;
  j["next_step"] = next_step_;
  j["steps"] = m.options.steps;
  j["adam_steps"] = adam_steps;
  j["parameters"] = nlohmann::json::array();
  for (const auto& e : m.named) j["parameters"].push_back({{"name", e.first}, {"shape", e.second.sizes().vec()}});
  // The safetensors file is self-contained (step counts included) and is what load_checkpoint trusts;
  // checkpoint.json is a readable summary of it.
  models::safetensors_write((std::filesystem::path(dir) / "checkpoint.safetensors").string(), tensors,
                            {{"next_step", std::to_string(next_step_)}});
  core::write_file_atomic((std::filesystem::path(dir) / "checkpoint.json").string(), j.dump(2) + "\n");
}

void AnimationOptimizer::load_checkpoint(const std::string& dir) {
  Impl& m = *impl_;
  const std::string jpath = (std::filesystem::path(dir) / "checkpoint.json").string();
  const std::string tpath = (std::filesystem::path(dir) / "checkpoint.safetensors").string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(core::read_file(jpath));
  } catch (const nlohmann::json::exception& e) {
    throw input_error(jpath, str_cat("not valid JSON: ", e.what()));
  }
  if (j.value("format", "") != "aniclipart-animate-checkpoint")
    throw input_error(jpath, "not an aniclipart animate checkpoint");
  const std::map<std::string, at::Tensor> t = models::safetensors_load_all(tpath);
  auto get = [&](const std::string& name) -> at::Tensor {
    const auto it = t.find(name);
    if (it == t.end()) throw input_error(tpath, "missing tensor " + name);
    return it->second;
  };
  const int64_t next = get("next_step").item<int64_t>();
  if (next < 0) throw input_error(tpath, "negative next_step");
  if (!get("base").equal(m.base))
    throw input_error(tpath, "the checkpoint's initial trajectories differ from this configuration's (different seed, rig or options)");
  at::NoGradGuard ng;
  for (auto& e : m.named) {
    const at::Tensor v = get("param." + e.first);
    if (v.sizes() != e.second.sizes())
      throw input_error(tpath, str_cat("parameter ", e.first, " has shape ", v.sizes(), ", expected ", e.second.sizes()));
    e.second.copy_(v);
    if (t.count("adam." + e.first + ".step") == 0) continue;
    auto st = std::make_unique<torch::optim::AdamParamState>();
    st->step(get("adam." + e.first + ".step").item<int64_t>());
    st->exp_avg(get("adam." + e.first + ".exp_avg").to(e.second.options()).clone());
    st->exp_avg_sq(get("adam." + e.first + ".exp_avg_sq").to(e.second.options()).clone());
    m.adam->state()[key_of(e.second)] = std::move(st);
  }
  next_step_ = next;
}

}  // namespace aniclipart::animate
