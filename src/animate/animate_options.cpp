// Validation and the JSON form of AnimateOptions.
#include "aniclipart/animate/animate_options.h"

#include <nlohmann/json.hpp>

#include <cmath>

#include "aniclipart/anim/export_animation.h"
#include "aniclipart/core/error.h"
#include "aniclipart/rig/rig.h"

namespace aniclipart::animate {

void validate_options(const AnimateOptions& o) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw usage_error(what);
  };
  need(!o.prompt.empty(), "--prompt is required (the text describing the motion)");
  need(o.frames >= 1, str_cat("--frames must be >= 1, got ", o.frames));
  need(o.loop_count >= 0 && o.loop_count <= 16, str_cat("--loop-count must be in [0, 16], got ", o.loop_count));
  need(o.loop_count == 0 || o.frames >= 2 * o.loop_count,
       str_cat("--frames ", o.frames, " is too few for --loop-count ", o.loop_count, " (need >= ", 2 * o.loop_count, ")"));
  need(o.fps > 0 && std::isfinite(o.fps), "--fps must be positive");
  need(o.render_size >= 8 && o.render_size <= 4096, str_cat("--render-size must be in [8, 4096], got ", o.render_size));
  need(o.steps >= 0, str_cat("--steps must be >= 0, got ", o.steps));
  need(o.lr >= 0 && std::isfinite(o.lr), "--lr must be >= 0 (0 = automatic)");
  need(o.lr_init > 0 && o.lr_final > 0, "--lr-init and --lr-final must be positive");
  need(o.lr_delay_mult >= 0 && o.lr_delay_mult <= 1, "--lr-delay-mult must be in [0, 1]");
  need(o.lr_delay_steps >= 0, "--lr-delay-steps must be >= 0");
  need(o.guidance_scale >= 0, "--guidance must be >= 0");
  need(o.t_min >= 1 && o.t_min <= o.t_max && o.t_max <= 999,
       str_cat("--t-range must satisfy 1 <= min <= max <= 999, got ", o.t_min, ",", o.t_max));
  need(o.skeleton_weight >= 0, "--skeleton-weight must be >= 0");
  need(o.inter_dim >= 2 && o.inter_dim % 2 == 0, "--inter-dim must be even and >= 2");
  need(o.mlp_dropout >= 0 && o.mlp_dropout < 1, "--mlp-dropout must be in [0, 1)");
  need(o.order >= 1 && o.order <= 16, str_cat("Bézier order must be in [1, 16], got ", o.order));
  need(o.bezier_radius >= 0, "--bezier-radius must be >= 0");
  need(o.deformation == "arap" || o.deformation == "lbs" || o.deformation == "none",
       "--deformation must be arap, lbs or none, got '" + o.deformation + "'");
  need(o.handle_weight > 0, "--handle-weight must be positive");
  need(o.checkpoint_every >= 0 && o.preview_every >= 0, "--checkpoint-every and --preview-every must be >= 0");
  rig::rig_template_from_name(o.rig.rig_template);  // usage_error naming the accepted values
  need(o.device == "cpu" || o.device == "cuda", "--device must be cpu or cuda, got '" + o.device + "'");
  need(o.dtype == "auto" || o.dtype == "float32" || o.dtype == "float16" || o.dtype == "bfloat16",
       "--dtype must be auto, float32, float16 or bfloat16, got '" + o.dtype + "'");
  for (const auto& f : o.formats) anim::parse_export_format(f);  // usage_error listing the names
  need(o.loss != LossKind::XCLIP || !o.xclip_model.empty(), "--loss xclip needs --xclip DIR (an X-CLIP model folder)");
  need(o.image_sds_size >= 64 && o.image_sds_size <= 1024 && o.image_sds_size % 8 == 0,
       str_cat("--image-sds-size must be a multiple of 8 in [64, 1024], got ", o.image_sds_size));
  need(o.image_sds_frames == "poses" || o.image_sds_frames == "all",
       "--image-sds-frames must be poses or all, got '" + o.image_sds_frames + "'");
  need(o.rig.canvas >= 16 && o.rig.canvas <= 4096, "--canvas must be in [16, 4096]");
}

double effective_lr(const AnimateOptions& o) {
  if (o.lr > 0) return o.lr;
  return o.mlp && o.deformation != "none" ? 0.005 : 0.5;
}

std::string effective_dtype(const AnimateOptions& o) {
  if (o.dtype != "auto") return o.dtype;
  return o.device == "cuda" ? "float16" : "float32";
}

std::string trajectory_spec(const AnimateOptions& o) {
  return o.trajectory == TrajectoryMode::PerFrame ? "per-frame" : "bezier:" + std::to_string(o.order);
}

void parse_trajectory_spec(const std::string& spec, AnimateOptions& o) {
  if (spec == "per-frame") {
    o.trajectory = TrajectoryMode::PerFrame;
    return;
  }
  if (spec == "bezier") {
    o.trajectory = TrajectoryMode::Bezier;
    return;
  }
  if (spec.rfind("bezier:", 0) == 0) {
    const std::string n = spec.substr(7);
    if (!n.empty() && n.find_first_not_of("0123456789") == std::string::npos && n.size() <= 2) {
      o.trajectory = TrajectoryMode::Bezier;
      o.order = std::stoi(n);
      if (o.order >= 1) return;
    }
  }
  throw usage_error("--trajectory must be bezier:N (N = the curve order, e.g. bezier:3) or per-frame, got '" + spec + "'");
}

std::string loss_name(LossKind k) {
  switch (k) {
    case LossKind::XCLIP: return "xclip";
    case LossKind::ImageSDS: return "image-sds";
    case LossKind::VideoSDS: break;
  }
  return "video-sds";
}

LossKind parse_loss(const std::string& name) {
  if (name == "video-sds" || name == "sds") return LossKind::VideoSDS;
  if (name == "xclip") return LossKind::XCLIP;
  if (name == "image-sds") return LossKind::ImageSDS;
  throw usage_error("--loss must be video-sds, image-sds or xclip, got '" + name + "'");
}

std::string options_to_json(const AnimateOptions& o) {
  nlohmann::json j;
  j["format"] = "aniclipart-animate-config";
  j["version"] = 1;
  j["input"] = o.input;
  j["prompt"] = o.prompt;
  j["negative_prompt"] = o.negative_prompt;
  j["model"] = o.model;
  j["variant"] = o.variant;
  j["xclip_model"] = o.xclip_model;
  j["image_model"] = o.image_model;
  j["rig"] = {{"rig", o.rig.rig},         {"keypoints", o.rig.keypoints}, {"pose", o.rig.pose},
              {"skeleton", o.rig.skeleton}, {"layers", o.rig.layers},     {"rho", o.rig.rho},
              {"min_angle", o.rig.min_angle}, {"max_area", o.rig.max_area}, {"canvas", o.rig.canvas},
              {"subdivide", o.rig.subdivide}, {"template", o.rig.rig_template}};
  j["frames"] = o.frames;
  j["fps"] = o.fps;
  j["loop_count"] = o.loop_count;
  j["render_size"] = o.render_size;
  j["steps"] = o.steps;
  j["lr"] = o.lr;
  j["lr_effective"] = effective_lr(o);
  j["lr_init"] = o.lr_init;
  j["lr_final"] = o.lr_final;
  j["lr_delay_mult"] = o.lr_delay_mult;
  j["lr_delay_steps"] = o.lr_delay_steps;
  j["const_lr"] = o.const_lr;
  j["loss"] = loss_name(o.loss);
  j["guidance_scale"] = o.guidance_scale;
  j["t_min"] = o.t_min;
  j["t_max"] = o.t_max;
  j["augment"] = o.augment;
  j["same_noise_for_frames"] = o.same_noise_for_frames;
  j["image_sds_size"] = o.image_sds_size;
  j["image_sds_frames"] = o.image_sds_frames;
  j["skeleton"] = o.skeleton;
  j["skeleton_weight"] = o.skeleton_weight;
  j["mlp"] = o.mlp;
  j["inter_dim"] = o.inter_dim;
  j["normalize_input"] = o.normalize_input;
  j["mlp_dropout"] = o.mlp_dropout;
  j["trajectory"] = trajectory_spec(o);
  j["pin_start"] = o.pin_start;
  j["bezier_radius"] = o.bezier_radius;
  j["deformation"] = o.deformation;
  j["handle_weight"] = o.handle_weight;
  j["seed"] = o.seed;
  j["checkpoint_every"] = o.checkpoint_every;
  j["preview_every"] = o.preview_every;
  j["device"] = o.device;
  j["dtype"] = o.dtype;
  j["formats"] = o.formats;
  return j.dump(2) + "\n";
}

AnimateOptions options_from_json(const std::string& text, const std::string& file) {
  AnimateOptions o;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object() || j.value("format", "") != "aniclipart-animate-config")
      throw input_error(file, "not an aniclipart animate configuration (\"format\" must be \"aniclipart-animate-config\")");
    auto get = [&](const char* key, auto& field) {
      if (j.contains(key)) field = j.at(key).get<std::decay_t<decltype(field)>>();
    };
    get("input", o.input);
    get("prompt", o.prompt);
    get("negative_prompt", o.negative_prompt);
    get("model", o.model);
    get("variant", o.variant);
    get("xclip_model", o.xclip_model);
    get("image_model", o.image_model);
    if (j.contains("rig")) {
      const auto& r = j.at("rig");
      auto rget = [&](const char* key, auto& field) {
        if (r.contains(key)) field = r.at(key).get<std::decay_t<decltype(field)>>();
      };
      rget("rig", o.rig.rig);
      rget("keypoints", o.rig.keypoints);
      rget("pose", o.rig.pose);
      rget("skeleton", o.rig.skeleton);
      rget("layers", o.rig.layers);
      rget("rho", o.rig.rho);
      rget("min_angle", o.rig.min_angle);
      rget("max_area", o.rig.max_area);
      rget("canvas", o.rig.canvas);
      rget("subdivide", o.rig.subdivide);
      rget("template", o.rig.rig_template);
    }
    get("frames", o.frames);
    get("fps", o.fps);
    get("loop_count", o.loop_count);
    get("render_size", o.render_size);
    get("steps", o.steps);
    get("lr", o.lr);
    get("lr_init", o.lr_init);
    get("lr_final", o.lr_final);
    get("lr_delay_mult", o.lr_delay_mult);
    get("lr_delay_steps", o.lr_delay_steps);
    get("const_lr", o.const_lr);
    if (j.contains("loss")) o.loss = parse_loss(j.at("loss").get<std::string>());
    get("guidance_scale", o.guidance_scale);
    get("t_min", o.t_min);
    get("t_max", o.t_max);
    get("augment", o.augment);
    get("same_noise_for_frames", o.same_noise_for_frames);
    get("image_sds_size", o.image_sds_size);
    get("image_sds_frames", o.image_sds_frames);
    get("skeleton", o.skeleton);
    get("skeleton_weight", o.skeleton_weight);
    get("mlp", o.mlp);
    get("inter_dim", o.inter_dim);
    get("normalize_input", o.normalize_input);
    get("mlp_dropout", o.mlp_dropout);
    if (j.contains("trajectory")) parse_trajectory_spec(j.at("trajectory").get<std::string>(), o);
    get("pin_start", o.pin_start);
    get("bezier_radius", o.bezier_radius);
    get("deformation", o.deformation);
    get("handle_weight", o.handle_weight);
    get("seed", o.seed);
    get("checkpoint_every", o.checkpoint_every);
    get("preview_every", o.preview_every);
    get("device", o.device);
    get("dtype", o.dtype);
    get("formats", o.formats);
  } catch (const nlohmann::json::exception& e) {
    throw input_error(file, str_cat("malformed configuration: ", e.what()));
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::Usage) throw input_error(file, e.what());
    throw;
  }
  return o;
}

}  // namespace aniclipart::animate
