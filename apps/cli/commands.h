// Each CLI command registers itself on the app; its callback runs the library and throws
// aniclipart::Error on failure (main() maps the error kind to the exit code).
#pragma once

namespace CLI {
class App;
}

namespace aniclipart::cli {

void add_render_command(CLI::App& app);     // render: SVG → PNG
void add_inspect_command(CLI::App& app);    // inspect: paths, points, paints, warnings
void add_normalize_command(CLI::App& app);  // normalize: SVG → normalized SVG
void add_dev_commands(CLI::App& app);       // dev: forward, tokenize, keys (model parity tools)
void add_pose_command(CLI::App& app);       // pose: rig.json + keypoint targets → deformed meshes (ARAP/LBS)
void add_rig_command(CLI::App& app);        // rig: SVG → rig.json (keypoints, bones, mesh, bindings)
void add_export_command(CLI::App& app);     // export: anim.json → GIF, MP4, WebP, PNG, SVG, Lottie, HTML
void add_eval_command(CLI::App& app);       // eval: vector motion metrics, CLIP / X-CLIP scores
void add_animate_command(CLI::App& app);    // animate: SVG/PNG + prompt → animation (video SDS)
void add_studio_command(CLI::App& app);
void add_batch_command(CLI::App& app);      // batch: a job file of animations (resumable, sharded, Slurm)     // studio: the local web app (rig, pose, runs, exports)

}  // namespace aniclipart::cli
