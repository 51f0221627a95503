// video::write_mp4: checks, the atomic write, and the encoder plugin opened on first use.
#include "aniclipart/video/mp4.h"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <mutex>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "mp4_plugin.h"

namespace aniclipart::video {
namespace {

using EncodeFn = decltype(&aniclipart_encode_mp4);

bool known_preset(const std::string& p) {
  for (const char* k : {"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower", "veryslow",
                        "placebo"})
    if (p == k) return true;
  return false;
}

// Where the plugin may be: $ANICLIPART_MP4_PLUGIN alone when it is set; else beside the executable,
// ../lib/aniclipart from it, the install prefix, the build tree.
std::vector<std::string> plugin_candidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("ANICLIPART_MP4_PLUGIN"); env && *env) return {env};
  char self[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n > 0) {
    self[n] = 0;
    std::string dir(self);
    dir.resize(dir.rfind('/') + 1);
    out.push_back(dir + detail::kMp4PluginName);
    out.push_back(dir + "../lib/aniclipart/" + detail::kMp4PluginName);
  }
#ifdef ANICLIPART_MP4_PLUGIN_INSTALLED
  out.push_back(ANICLIPART_MP4_PLUGIN_INSTALLED);
#endif
#ifdef ANICLIPART_MP4_PLUGIN_BUILT
  out.push_back(ANICLIPART_MP4_PLUGIN_BUILT);
#endif
  return out;
}

EncodeFn load_encoder() {
  std::string tried;
  for (const std::string& path : plugin_candidates()) {
    if (::access(path.c_str(), R_OK) != 0) {
      tried += "\n  " + path + " (not there)";
      continue;
    }
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept open for the process
    if (!handle) {
      const char* e = ::dlerror();
      tried += "\n  " + path + " (" + (e ? e : "cannot load") + ")";
      continue;
    }
    if (auto fn = reinterpret_cast<EncodeFn>(::dlsym(handle, "aniclipart_encode_mp4"))) return fn;
    tried += "\n  " + path + " (no aniclipart_encode_mp4)";
  }
  throw Error(ErrorKind::Internal, str_cat("write_mp4: cannot load the MP4 encoder ", detail::kMp4PluginName,
                                           " (FFmpeg), which is built and installed with aniclipart; tried:", tried,
                                           "\n  set ANICLIPART_MP4_PLUGIN to its path"));
}

EncodeFn encoder() {
  static std::mutex m;
  static EncodeFn fn = nullptr;
  const std::lock_guard<std::mutex> lock(m);
  if (!fn) fn = load_encoder();  // a failure is retried on the next call
  return fn;
}

}  // namespace

void write_mp4(const std::string& path, const std::vector<imageio::ImageRgba8>& frames, const Mp4Options& o) {
  check_frames(frames, "write_mp4", path);
  check_fps(o.fps, "write_mp4");
  if (o.crf < 0 || o.crf > 51) throw usage_error(str_cat("write_mp4: crf must be in 0..51, got ", o.crf));
  if (!known_preset(o.preset)) throw usage_error("write_mp4: unknown x264 preset '" + o.preset + "' (ultrafast … veryslow)");
  if (o.keyframe_interval < 0)
    throw usage_error(str_cat("write_mp4: keyframe_interval must be ≥ 0, got ", o.keyframe_interval));
  const EncodeFn encode = encoder();
  core::write_via_temp(path, [&](const std::string& tmp) { encode(path.c_str(), tmp.c_str(), &frames, &o); });
}

}  // namespace aniclipart::video
