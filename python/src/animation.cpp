// Animations (anim.json), exports, the animate loop and the motion metrics for Python.
#include <ATen/ATen.h>

#include <nlohmann/json.hpp>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/export_animation.h"
#include "aniclipart/anim/playback.h"
#include "aniclipart/animate/animate_options.h"
#include "aniclipart/animate/optimize.h"
#include "aniclipart/animate/run.h"
#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/eval/animation_metrics.h"
#include "bindings.h"

namespace aniclipart::python {

namespace {

// The Python value of a JSON-able object, through its text (options dicts are small).
nlohmann::json to_json(const py::handle& obj) {
  py::module_ json = py::module_::import("json");
  return nlohmann::json::parse(py::str(json.attr("dumps")(obj)).cast<std::string>());
}

}  // namespace

void bind_animation(py::module_& m) {
  py::class_<anim::Animation>(m, "Animation", "An animation file (anim.json): the rig, the keypoint trajectories, playback settings.")
      .def_static("read", &anim::read_animation, py::arg("path"), "reads and validates an anim.json file")
      .def_static("from_json", [](const std::string& t) { return anim::animation_from_json(t, "<string>"); }, py::arg("text"))
      .def("to_json", &anim::animation_to_json)
      .def("write", [](const anim::Animation& a, const std::string& path) { anim::write_animation(path, a); }, py::arg("path"))
      .def_readwrite("fps", &anim::Animation::fps)
      .def_readonly("frames", &anim::Animation::frames, "number of video frames N")
      .def_readonly("loop_count", &anim::Animation::loop_count)
      .def_readonly("width", &anim::Animation::width)
      .def_readonly("height", &anim::Animation::height)
      .def_readonly("rig_json", &anim::Animation::rig_json)
      .def_property_readonly("trajectory", [](const anim::Animation& a) { return anim::trajectory_tensor(a.trajectory); },
                             "the stored trajectories (float64; shape depends on the kind)")
      .def_property_readonly("kind", [](const anim::Animation& a) { return anim::trajectory_kind_name(a.kind); })
      .def("frame_keypoints", [](const anim::Animation& a) { return anim::frame_keypoints(anim::play(a)); },
           "keypoints of every video frame, [N, K, 2] float64 canvas px")
      .def("frame_scenes", [](const anim::Animation& a) { return anim::frame_scenes(anim::bake(a)); },
           "one posed Scene per video frame")
      .def("render", [](const anim::Animation& a, int width, int height) {
        const auto frames = anim::render_frames(anim::bake(a), width, height, a.background);
        at::Tensor out = at::empty({static_cast<int64_t>(frames.size()), height, width, 4}, at::kByte);
        for (size_t i = 0; i < frames.size(); ++i)
          std::memcpy(out[static_cast<int64_t>(i)].data_ptr<uint8_t>(), frames[i].pixels.data(), frames[i].pixels.size());
        return out;
      }, py::arg("width") = 256, py::arg("height") = 256, "the N frames over the animation's background, [N, H, W, 4] uint8 RGBA")
      .def("export", [](const anim::Animation& a, const std::string& path, const std::string& format, int width, int height) {
        const anim::ExportFormat f = format.empty() ? anim::export_format_for_path(path) : anim::parse_export_format(format);
        anim::ExportOptions o;
        o.width = width, o.height = height;
        py::gil_scoped_release release;
        return anim::export_animation(anim::bake(a, path), path, f, o);
      }, py::arg("path"), py::arg("format") = "", py::arg("width") = 0, py::arg("height") = 0,
         "Writes the animation as gif, mp4, webp, png (a folder), sprite, svg, svg-frames (a folder), lottie, "
         "dotlottie or html (format from the extension when not given). Returns the files written.");

  m.def("animate", [](const std::string& input, const std::string& prompt, const std::string& output,
                      py::dict options, py::object progress, int64_t stop_after) {
    nlohmann::json j = to_json(options);
    j["format"] = "aniclipart-animate-config";
    j["input"] = input;
    j["prompt"] = prompt;
    animate::AnimateOptions o = animate::options_from_json(j.dump(), "animate options");
    animate::RunControl control;
    control.progress = false;
    control.stop_after = stop_after;
    if (!progress.is_none())
      control.on_step = [&progress](const animate::StepReport& r, const animate::AnimationOptimizer&) {
        py::gil_scoped_acquire acquire;
        py::dict d;
        d["step"] = r.step + 1;
        d["loss"] = r.loss;
        d["guidance"] = r.guidance;
        d["skeleton"] = r.skeleton;
        d["t"] = r.t;
        d["lr"] = r.lr;
        progress(d);
      };
    // A Python exception in the callback stops the run (the checkpoint stays resumable) and is raised again.
    std::unique_ptr<py::error_already_set> callback_error;
    const auto user_step = control.on_step;
    if (user_step)
      control.on_step = [&](const animate::StepReport& r, const animate::AnimationOptimizer& opt) {
        if (callback_error) return;
        try {
          user_step(r, opt);
        } catch (py::error_already_set& e) {
          callback_error = std::make_unique<py::error_already_set>(std::move(e));
        }
      };
    control.should_stop = [&] { return callback_error != nullptr; };
    animate::RunResult res;
    {
      py::gil_scoped_release release;
      res = animate::start_run(o, output, control);
    }
    if (callback_error) throw std::move(*callback_error);
    py::dict d;
    d["steps_done"] = res.steps_done;
    d["complete"] = res.complete;
    d["outputs"] = res.outputs;
    return d;
  }, py::arg("input"), py::arg("prompt"), py::arg("output"), py::arg("options") = py::dict(),
     py::arg("progress") = py::none(), py::arg("stop_after") = -1,
     "Runs `aniclipart animate` into the folder `output`. options: the config.json keys (frames, steps, seed, "
     "model, loss, render_size, deformation, …; docs/animate.md). progress(dict) is called after every step.");
  m.def("resume", [](const std::string& output, int64_t stop_after) {
    animate::RunControl control;
    control.progress = false;
    control.stop_after = stop_after;
    animate::RunResult res;
    {
      py::gil_scoped_release release;
      res = animate::resume_run(output, control);
    }
    py::dict d;
    d["steps_done"] = res.steps_done;
    d["complete"] = res.complete;
    d["outputs"] = res.outputs;
    return d;
  }, py::arg("output"), py::arg("stop_after") = -1, "Continues a run folder from its checkpoint.");
  m.def("eval_motion", [](const anim::Animation& a) {
    const eval::MotionMetrics mm = eval::animation_motion_metrics(anim::play(a));
    py::dict d;
    d["motion_vibrancy"] = mm.motion_vibrancy;
    d["temporal_consistency"] = mm.temporal_consistency;
    d["geometric_deviation"] = mm.geometric_deviation;
    d["frames"] = mm.frames;
    d["keypoints"] = mm.keypoints;
    d["points"] = mm.points;
    return d;
  }, py::arg("animation"), "The paper's vector motion metrics of an animation (as `aniclipart eval motion`).");
}

}  // namespace aniclipart::python
