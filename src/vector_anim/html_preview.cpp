#include "aniclipart/vector_anim/html_preview.h"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/vector_anim/animated_svg.h"
#include "frame_values.h"

namespace aniclipart::vector_anim {

namespace {

using nlohmann::json;
using detail::num;
using detail::round_to;

json points_json(const std::vector<svg::Vec2>& pts) {
  json a = json::array();
  for (const svg::Vec2& p : pts) a.push_back(json::array({round_to(p.x, 2), round_to(p.y, 2)}));
  return a;
}

void validate_overlay(const VectorAnimation& a, const PreviewOverlay& o) {
  const size_t frames = a.frames.size();
  if (!o.keypoints_per_frame.empty() && o.keypoints_per_frame.size() != frames)
    throw usage_error(str_cat("preview overlay: keypoints for ", o.keypoints_per_frame.size(),
                              " frames, the animation has ", frames));
  const size_t k = o.keypoints_per_frame.empty() ? 0 : o.keypoints_per_frame[0].size();
  for (size_t f = 0; f < o.keypoints_per_frame.size(); ++f)
    if (o.keypoints_per_frame[f].size() != k)
      throw usage_error(str_cat("preview overlay: frame ", f, " has ", o.keypoints_per_frame[f].size(),
                                " keypoints, frame 0 has ", k));
  for (size_t b = 0; b < o.bones.size(); ++b)
    for (int e : o.bones[b])
      if (e < 0 || static_cast<size_t>(e) >= k)
        throw usage_error(str_cat("preview overlay: bone ", b, " refers to keypoint ", e, " of ", k));
  if (!o.layer_triangles.empty() && o.layer_triangles.size() != o.layer_vertices_per_frame.size())
    throw usage_error(str_cat("preview overlay: triangles for ", o.layer_triangles.size(), " layers, vertices for ",
                              o.layer_vertices_per_frame.size()));
  for (size_t l = 0; l < o.layer_vertices_per_frame.size(); ++l) {
    const auto& per_frame = o.layer_vertices_per_frame[l];
    if (per_frame.size() != frames)
      throw usage_error(str_cat("preview overlay: layer ", l, " has mesh vertices for ", per_frame.size(),
                                " frames, the animation has ", frames));
    const size_t nv = per_frame.empty() ? 0 : per_frame[0].size();
    for (size_t f = 0; f < per_frame.size(); ++f)
      if (per_frame[f].size() != nv)
        throw usage_error(str_cat("preview overlay: layer ", l, ", frame ", f, " has ", per_frame[f].size(),
                                  " mesh vertices, frame 0 has ", nv));
    if (l < o.layer_triangles.size())
      for (size_t t = 0; t < o.layer_triangles[l].size(); ++t)
        for (int v : o.layer_triangles[l][t])
          if (v < 0 || static_cast<size_t>(v) >= nv)
            throw usage_error(str_cat("preview overlay: layer ", l, ", triangle ", t, " refers to vertex ", v, " of ",
                                      nv));
  }
}

// The animated SVG for inlining into HTML: no XML declaration, no namespace URIs (the HTML parser
// puts <svg> content into the SVG namespace by itself).
std::string inline_svg(std::string svg) {
  const size_t root = svg.find("<svg");
  if (root != std::string::npos) svg.erase(0, root);
  for (const std::string attr : {" xmlns=\"http://www.w3.org/2000/svg\"", " xmlns:aniclipart=\"urn:aniclipart:svg\""}) {
    const size_t at = svg.find(attr);
    if (at != std::string::npos) svg.erase(at, attr.size());
  }
  return svg;
}

const char* kStyle = R"(
body { font: 14px system-ui, sans-serif; margin: 16px; background: #f4f4f4; color: #222; }
#stage { position: relative; display: inline-block; background:
  repeating-conic-gradient(#ddd 0 25%, #fff 0 50%) 0 0 / 16px 16px; border: 1px solid #999; }
#stage > svg { display: block; }
#overlay { position: absolute; left: 0; top: 0; pointer-events: none; }
#controls { margin-top: 8px; display: flex; gap: 12px; align-items: center; flex-wrap: wrap; }
#scrub { width: 240px; }
#fps { width: 5em; }
)";

const char* kScript = R"(
(function () {
  const art = document.querySelector('#stage > svg');
  const overlay = document.getElementById('overlay');
  const scrub = document.getElementById('scrub');
  const counter = document.getElementById('counter');
  const playButton = document.getElementById('play');
  const fpsInput = document.getElementById('fps');
  const N = DATA.frames, baseFps = DATA.fps;
  let frame = 0, playing = true, fps = baseFps, last = null, acc = 0;
  const shown = (id) => document.getElementById(id).checked;
  function pts(p) { return p.map((q) => q[0] + ',' + q[1]).join(' '); }
  function drawOverlay(f) {
    let m = '';
    if (shown('show-mesh')) {
      DATA.layer_triangles.forEach((tris, l) => {
        const v = DATA.layer_vertices[l][f];
        tris.forEach((t) => {
          m += '<polygon class="mesh" points="' + pts([v[t[0]], v[t[1]], v[t[2]]]) + '"/>';
        });
      });
    }
    if (shown('show-trajectories')) {
      DATA.trajectories.forEach((t) => { m += '<polyline class="trajectory" points="' + pts(t) + '"/>'; });
    }
    const k = DATA.keypoints.length ? DATA.keypoints[f] : [];
    if (shown('show-bones')) {
      DATA.bones.forEach((b) => {
        m += '<line class="bone" x1="' + k[b[0]][0] + '" y1="' + k[b[0]][1] + '" x2="' + k[b[1]][0] +
             '" y2="' + k[b[1]][1] + '"/>';
      });
    }
    if (shown('show-keypoints')) {
      k.forEach((p) => { m += '<circle class="keypoint" cx="' + p[0] + '" cy="' + p[1] + '" r="3"/>'; });
    }
    overlay.innerHTML = '<style>.mesh{fill:none;stroke:#0a7;stroke-width:0.6px;vector-effect:non-scaling-stroke}' +
      '.trajectory{fill:none;stroke:#e60;stroke-width:1.5px;vector-effect:non-scaling-stroke}' +
      '.bone{stroke:#06f;stroke-width:2px;vector-effect:non-scaling-stroke}' +
      '.keypoint{fill:#f03;stroke:#fff;stroke-width:1px;vector-effect:non-scaling-stroke}</style>' + m;
  }
  function show(f) {
    frame = ((f % N) + N) % N;
    // Frame f is shown from f/fps to (f+1)/fps on the SVG's own timeline: sample its middle.
    if (art.setCurrentTime) art.setCurrentTime((frame + 0.5) / baseFps);
    scrub.value = frame;
    counter.textContent = 'frame ' + (frame + 1) + ' / ' + N;
    drawOverlay(frame);
  }
  function tick(ts) {
    if (playing) {
      if (last !== null) {
        acc += (ts - last) / 1000 * fps;
        const steps = Math.floor(acc);
        if (steps > 0) { acc -= steps; show(frame + steps); }
      }
      last = ts;
    } else {
      last = null;
    }
    requestAnimationFrame(tick);
  }
  if (art.pauseAnimations) art.pauseAnimations();
  playButton.addEventListener('click', () => {
    playing = !playing;
    playButton.textContent = playing ? 'Pause' : 'Play';
  });
  scrub.addEventListener('input', () => { playing = false; playButton.textContent = 'Play'; show(+scrub.value); });
  fpsInput.addEventListener('change', () => { const v = +fpsInput.value; if (v > 0) fps = v; });
  ['show-mesh', 'show-keypoints', 'show-bones', 'show-trajectories'].forEach((id) =>
    document.getElementById(id).addEventListener('change', () => drawOverlay(frame)));
  show(0);
  // For tests and tools: the number of frames the page's animation holds.
  const anim = art.querySelector('animate[attributeName="d"]');
  document.body.setAttribute('data-loaded-frames', anim ? anim.getAttribute('values').split(';').length : N);
  requestAnimationFrame(tick);
})();
)";

}  // namespace

std::string html_preview(const VectorAnimation& a, const PreviewOverlay& o) {
  validate_animation(a);
  validate_overlay(a, o);
  AnimatedSvgOptions svg_options;
  svg_options.interpolation = Interpolation::Hold;
  svg_options.id_prefix = "preview-";
  const std::string art = inline_svg(animated_svg(a, svg_options));
  const svg::Scene& s0 = a.frames[0];
  const size_t frames = a.frames.size();

  json data;
  data["frames"] = frames;
  data["fps"] = a.fps;
  data["keypoints"] = json::array();
  for (const auto& k : o.keypoints_per_frame) data["keypoints"].push_back(points_json(k));
  data["bones"] = json::array();
  for (const auto& b : o.bones) data["bones"].push_back(json::array({b[0], b[1]}));
  data["layer_triangles"] = json::array();
  data["layer_vertices"] = json::array();
  for (size_t l = 0; l < o.layer_vertices_per_frame.size(); ++l) {
    json tris = json::array();
    if (l < o.layer_triangles.size())
      for (const auto& t : o.layer_triangles[l]) tris.push_back(json::array({t[0], t[1], t[2]}));
    data["layer_triangles"].push_back(std::move(tris));
    json per_frame = json::array();
    for (const auto& v : o.layer_vertices_per_frame[l]) per_frame.push_back(points_json(v));
    data["layer_vertices"].push_back(std::move(per_frame));
  }
  data["trajectories"] = json::array();
  for (const auto& t : o.trajectories) data["trajectories"].push_back(points_json(t));
  std::string data_text = data.dump();
  for (size_t at = 0; (at = data_text.find("</", at)) != std::string::npos; at += 3) data_text.replace(at, 2, "<\\/");

  const auto checkbox = [](const char* id, const char* label, bool enabled) {
    return std::string("<label><input type=\"checkbox\" id=\"") + id + "\"" + (enabled ? " checked" : " disabled") +
           "> " + label + "</label>\n";
  };
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<title>aniclipart preview</title>\n<style>" + std::string(kStyle) + "</style>\n</head>\n";
  h += "<body data-frames=\"" + std::to_string(frames) + "\" data-fps=\"" + num(a.fps) + "\">\n";
  h += "<div id=\"stage\">\n" + art;
  h += "<svg id=\"overlay\" width=\"" + num(s0.width) + "\" height=\"" + num(s0.height) + "\" viewBox=\"0 0 " +
       num(s0.width) + " " + num(s0.height) + "\"></svg>\n</div>\n";
  h += "<div id=\"controls\">\n<button id=\"play\" type=\"button\">Pause</button>\n";
  h += "<input id=\"scrub\" type=\"range\" min=\"0\" max=\"" + std::to_string(frames - 1) + "\" step=\"1\" value=\"0\">\n";
  h += "<span id=\"counter\">frame 1 / " + std::to_string(frames) + "</span>\n";
  h += "<label>fps <input id=\"fps\" type=\"number\" min=\"0.1\" step=\"0.1\" value=\"" + num(a.fps) + "\"></label>\n";
  h += checkbox("show-mesh", "mesh", !o.layer_vertices_per_frame.empty());
  h += checkbox("show-keypoints", "keypoints", !o.keypoints_per_frame.empty());
  h += checkbox("show-bones", "bones", !o.bones.empty());
  h += checkbox("show-trajectories", "trajectories", !o.trajectories.empty());
  h += "</div>\n<script>\nconst DATA = " + data_text + ";\n" + kScript + "</script>\n</body>\n</html>\n";
  return h;
}

void write_html_preview(const std::string& path, const VectorAnimation& a, const PreviewOverlay& o) {
  core::write_file_atomic(path, html_preview(a, o));
}

}  // namespace aniclipart::vector_anim
