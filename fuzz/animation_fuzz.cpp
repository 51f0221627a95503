// libFuzzer target for the animation file and its playback without LibTorch (what `aniclipart
// export` runs): any byte string must either be read, baked and rendered, or throw
// aniclipart::Error; anything else (crash, hang, sanitizer report, other exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "aniclipart/anim/animation.h"
#include "aniclipart/anim/baked.h"
#include "aniclipart/core/error.h"
#include "aniclipart/rig/rig.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const aniclipart::anim::Animation a = aniclipart::anim::animation_from_json(text, "fuzz.json");
    // What is written must read back.
    (void)aniclipart::anim::animation_from_json(aniclipart::anim::animation_to_json(a), "written.json");
    const aniclipart::anim::BakedAnimation b = aniclipart::anim::bake(a, "fuzz.json");
    if (!aniclipart::rig::is_bitmap_rig(b.rigged.rig)) (void)aniclipart::anim::frame_scenes(b);
    (void)aniclipart::anim::render_frames(b, 16, 16, a.background);
  } catch (const aniclipart::Error&) {
  }
  return 0;
}
