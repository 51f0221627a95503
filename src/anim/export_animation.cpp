// export_animation: one entry point for every output format.
#include "aniclipart/anim/export_animation.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "aniclipart/core/error.h"
#include "aniclipart/vector_anim/animated_svg.h"
#include "aniclipart/vector_anim/html_preview.h"
#include "aniclipart/vector_anim/lottie.h"
#include "aniclipart/video/gif.h"
#include "aniclipart/video/mp4.h"
#include "aniclipart/video/png_sequence.h"
#include "aniclipart/video/sprite_sheet.h"
#include "aniclipart/video/webp.h"

namespace aniclipart::anim {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

video::Rgb8 rgb8(const std::optional<svg::Rgba>& c) {
  if (!c) return {255, 255, 255};
  auto byte = [](float v) { return static_cast<uint8_t>(std::lround(std::min(1.f, std::max(0.f, v)) * 255)); };
  // An opaque background for formats without alpha; a translucent one is composited over white.
  const float a = c->a;
  return {byte(c->r * a + (1 - a)), byte(c->g * a + (1 - a)), byte(c->b * a + (1 - a))};
}

vector_anim::PreviewOverlay make_overlay(const BakedAnimation& b) {
  vector_anim::PreviewOverlay o;
  if (b.keypoints_per_pose.empty()) return o;
  o.keypoints_per_frame = motion::expand_to_frames(b.keypoints_per_pose, b.schedule);
  o.bones = b.rigged.rig.bones;
  for (size_t l = 0; l < b.layer_vertices_per_pose.size(); ++l) {
    o.layer_triangles.push_back(b.rigged.rig.layers[l].mesh.triangles);
    o.layer_vertices_per_frame.push_back(motion::expand_to_frames(b.layer_vertices_per_pose[l], b.schedule));
  }
  // Trajectories: each keypoint's path through the unique poses (finely sampled for Bézier curves).
  std::vector<PointList> path = b.keypoints_per_pose;
  if (b.anim.kind == TrajectoryKind::Bezier) {
    Animation fine = b.anim;
    fine.frames = 64, fine.loop_count = 0;
    path = keypoints_per_pose(fine, b.rigged.rig);
  }
  o.trajectories.assign(path.empty() ? 0 : path[0].size(), {});
  for (const PointList& pose : path)
    for (size_t k = 0; k < pose.size(); ++k) o.trajectories[k].push_back(pose[k]);
  return o;
}

}  // namespace

std::string export_format_name(ExportFormat f) {
  switch (f) {
    case ExportFormat::Gif: return "gif";
    case ExportFormat::Mp4: return "mp4";
    case ExportFormat::Webp: return "webp";
    case ExportFormat::PngSequence: return "png";
    case ExportFormat::SpriteSheet: return "sprite";
    case ExportFormat::AnimatedSvg: return "svg";
    case ExportFormat::FrameSvgs: return "svg-frames";
    case ExportFormat::Lottie: return "lottie";
    case ExportFormat::DotLottie: return "dotlottie";
    case ExportFormat::Html: return "html";
  }
  return "gif";
}

ExportFormat parse_export_format(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!n.empty() && n[0] == '.') n = n.substr(1);
  for (const ExportFormat f : {ExportFormat::Gif, ExportFormat::Mp4, ExportFormat::Webp, ExportFormat::PngSequence,
                               ExportFormat::SpriteSheet, ExportFormat::AnimatedSvg, ExportFormat::FrameSvgs,
                               ExportFormat::Lottie, ExportFormat::DotLottie, ExportFormat::Html})
    if (n == export_format_name(f)) return f;
  if (n == "json") return ExportFormat::Lottie;
  if (n == "htm") return ExportFormat::Html;
  throw usage_error(str_cat("unknown output format \"", name,
                            "\" (gif, mp4, webp, png, sprite, svg, svg-frames, lottie, dotlottie, html)"));
}

ExportFormat export_format_for_path(const std::string& path) {
  std::error_code ec;
  if (!path.empty() && (path.back() == '/' || fs::is_directory(path, ec))) return ExportFormat::PngSequence;
  const std::string e = lower_extension(path);
  if (e == ".gif") return ExportFormat::Gif;
  if (e == ".mp4") return ExportFormat::Mp4;
  if (e == ".webp") return ExportFormat::Webp;
  if (e == ".png") return ExportFormat::PngSequence;
  if (e == ".svg") return ExportFormat::AnimatedSvg;
  if (e == ".json") return ExportFormat::Lottie;
  if (e == ".lottie") return ExportFormat::DotLottie;
  if (e == ".html" || e == ".htm") return ExportFormat::Html;
  throw usage_error(str_cat(path, ": cannot tell the output format from the extension \"", e,
                            "\" (.gif .mp4 .webp .png .svg .json .lottie .html, or give --format)"));
}

bool is_vector_format(ExportFormat f) {
  return f == ExportFormat::AnimatedSvg || f == ExportFormat::FrameSvgs || f == ExportFormat::Lottie ||
         f == ExportFormat::DotLottie || f == ExportFormat::Html;
}

std::vector<std::string> export_animation(const BakedAnimation& p, const std::string& path, ExportFormat format,
                                          const ExportOptions& o) {
  const double fps = o.fps ? *o.fps : p.anim.fps;
  if (!(fps > 0) || !std::isfinite(fps)) throw usage_error(str_cat("fps must be a positive number, got ", fps));
  const std::optional<svg::Rgba> background = o.override_background ? o.background : p.anim.background;
  if (is_vector_format(format) && rig::is_bitmap_rig(p.rigged.rig))
    throw input_error(path, str_cat("cannot write ", export_format_name(format),
                                    ": the animation is of a bitmap (PNG) clipart, which has no vector paths; "
                                    "use gif, mp4, webp, png or sprite, or animate an SVG"));
  if (is_vector_format(format)) {
    vector_anim::VectorAnimation va;
    va.frames = frame_scenes(p);
    va.fps = fps;
    va.background = background;
    const vector_anim::Interpolation interp =
        o.linear ? vector_anim::Interpolation::Linear : vector_anim::Interpolation::Hold;
    switch (format) {
      case ExportFormat::AnimatedSvg: {
        vector_anim::AnimatedSvgOptions so;
        so.interpolation = interp;
        vector_anim::write_animated_svg(path, va, so);
        return {path};
      }
      case ExportFormat::FrameSvgs: return vector_anim::write_frame_svgs(path, va);
      case ExportFormat::Lottie:
      case ExportFormat::DotLottie: {
        vector_anim::LottieOptions lo;
        lo.interpolation = interp;
        lo.width = o.width, lo.height = o.height;
        if (format == ExportFormat::Lottie)
          vector_anim::write_lottie(path, va, lo);
        else
          vector_anim::write_dotlottie(path, va, lo);
        return {path};
      }
      case ExportFormat::Html:
        vector_anim::write_html_preview(path, va, o.overlay ? make_overlay(p) : vector_anim::PreviewOverlay{});
        return {path};
      default: break;
    }
  }
  int w = o.width, h = o.height;
  const double cw = p.anim.width, ch = p.anim.height;
  if (w < 0 || h < 0) throw usage_error(str_cat("size must be positive, got ", w, "x", h));
  if (w == 0 && h == 0) w = static_cast<int>(std::lround(cw)), h = static_cast<int>(std::lround(ch));
  else if (w == 0) w = std::max(1, static_cast<int>(std::lround(h * cw / ch)));
  else if (h == 0) h = std::max(1, static_cast<int>(std::lround(w * ch / cw)));
  // Formats without alpha (MP4, opaque GIF) composite over the background themselves; render on
  // transparent only when the output keeps alpha and the background is transparent.
  const std::vector<imageio::ImageRgba8> frames = render_frames(p, w, h, background);
  switch (format) {
    case ExportFormat::Gif: {
      video::GifOptions g;
      g.fps = fps;
      g.transparent = o.gif_transparent || !background;
      g.background = rgb8(background);
      video::write_gif(path, frames, g);
      return {path};
    }
    case ExportFormat::Mp4: {
      video::Mp4Options m;
      m.fps = fps;
      m.crf = o.crf;
      m.background = rgb8(background);
      video::write_mp4(path, frames, m);
      return {path};
    }
    case ExportFormat::Webp: {
      video::WebpOptions wo;
      wo.fps = fps;
      wo.lossless = !o.webp_lossy;
      wo.quality = o.quality;
      video::write_webp(path, frames, wo);
      return {path};
    }
    case ExportFormat::PngSequence: {
      std::string target = path;
      std::error_code ec;
      if (lower_extension(path) == ".png" && path.find('%') == std::string::npos)
        target = (fs::path(path).parent_path() / (fs::path(path).stem().string() + "_%04d.png")).string();
      return video::write_png_sequence(target, frames);
    }
    case ExportFormat::SpriteSheet: {
      video::SpriteSheetOptions s;
      s.fps = fps;
      video::write_sprite_sheet(path, frames, s);
      return {path};
    }
    default: break;
  }
  throw Error(ErrorKind::Internal, "export_animation: unhandled format");
}

}  // namespace aniclipart::anim
