#include "aniclipart/video/webp.h"

#include <webp/encode.h>
#include <webp/mux.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "aniclipart/video/frames.h"

namespace aniclipart::video {
namespace {

struct EncoderDelete {
  void operator()(WebPAnimEncoder* e) const { WebPAnimEncoderDelete(e); }
};

struct PictureGuard {
  WebPPicture pic;
  PictureGuard() { WebPPictureInit(&pic); }
  ~PictureGuard() { WebPPictureFree(&pic); }
};

struct DataGuard {
  WebPData data;
  DataGuard() { WebPDataInit(&data); }
  ~DataGuard() { WebPDataClear(&data); }
};

}  // namespace

void write_webp(const std::string& path, const std::vector<imageio::ImageRgba8>& frames, const WebpOptions& o) {
  check_frames(frames, "write_webp", path);
  check_fps(o.fps, "write_webp");
  if (o.loop < 0 || o.loop > 65535) throw usage_error(str_cat("write_webp: loop must be in 0..65535, got ", o.loop));
  if (!(o.quality >= 0 && o.quality <= 100))
    throw usage_error(str_cat("write_webp: quality must be in 0..100, got ", o.quality));
  if (o.method < 0 || o.method > 6) throw usage_error(str_cat("write_webp: method must be in 0..6, got ", o.method));
  const int w = frames[0].width, h = frames[0].height;
  if (w > WEBP_MAX_DIMENSION || h > WEBP_MAX_DIMENSION)
    throw usage_error(str_cat("write_webp: ", path, ": ", w, "x", h, " is larger than WebP allows (",
                              WEBP_MAX_DIMENSION, " per side)"));

  WebPAnimEncoderOptions eo;
  if (!WebPAnimEncoderOptionsInit(&eo)) throw Error(ErrorKind::Internal, "write_webp: libwebp version mismatch");
  // WebP's loop_count is the number of plays (0 = forever), as ours.
  eo.anim_params.loop_count = o.loop;
  eo.anim_params.bgcolor = 0x00000000;  // transparent canvas
  eo.allow_mixed = 0;
  std::unique_ptr<WebPAnimEncoder, EncoderDelete> enc(WebPAnimEncoderNew(w, h, &eo));
  if (!enc) throw Error(ErrorKind::Internal, "write_webp: cannot create the libwebp animation encoder");

  WebPConfig config;
  if (!WebPConfigInit(&config)) throw Error(ErrorKind::Internal, "write_webp: libwebp version mismatch");
  config.lossless = o.lossless ? 1 : 0;
  config.quality = o.quality;
  config.method = o.method;
  config.alpha_quality = 100;
  config.exact = o.lossless ? 1 : 0;
  if (!WebPValidateConfig(&config)) throw usage_error("write_webp: invalid libwebp settings");

  const std::vector<int64_t> ms = frame_boundaries(static_cast<int>(frames.size()), o.fps, 1000);
  if (ms.back() > INT32_MAX) throw usage_error("write_webp: the animation is longer than WebP timestamps allow");
  for (size_t i = 0; i < frames.size(); ++i) {
    PictureGuard p;
    p.pic.use_argb = 1;
    p.pic.width = w;
    p.pic.height = h;
    if (!WebPPictureImportRGBA(&p.pic, frames[i].pixels.data(), w * 4))
      throw Error(ErrorKind::Internal, "write_webp: out of memory importing a frame");
    if (!WebPAnimEncoderAdd(enc.get(), &p.pic, static_cast<int>(ms[i]), &config))
      throw Error(ErrorKind::Internal,
                  str_cat("write_webp: ", path, ": encoding frame ", i, " failed: ", WebPAnimEncoderGetError(enc.get())));
  }
  if (!WebPAnimEncoderAdd(enc.get(), nullptr, static_cast<int>(ms.back()), nullptr))
    throw Error(ErrorKind::Internal, str_cat("write_webp: ", path, ": ", WebPAnimEncoderGetError(enc.get())));
  DataGuard out;
  if (!WebPAnimEncoderAssemble(enc.get(), &out.data))
    throw Error(ErrorKind::Internal, str_cat("write_webp: ", path, ": ", WebPAnimEncoderGetError(enc.get())));
  core::write_file_atomic(path, std::string(reinterpret_cast<const char*>(out.data.bytes), out.data.size));
}

}  // namespace aniclipart::video
