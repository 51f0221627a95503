#include "aniclipart/video/gif.h"

#include <gif_lib.h>

#include <algorithm>
#include <cstring>
#include <memory>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"

namespace aniclipart::video {
namespace {

constexpr uint8_t kTransparentIndex = 0;

struct GifCloser {
  void operator()(GifFileType* g) const {
    int err = 0;
    EGifCloseFile(g, &err);
  }
};
struct MapFree {
  void operator()(ColorMapObject* m) const { GifFreeMapObject(m); }
};

// A giflib colour map of a power-of-two size (≥ 2) holding `colors` (after `offset` reserved slots).
std::unique_ptr<ColorMapObject, MapFree> make_map(const std::vector<Rgb8>& colors, int offset, Rgb8 reserved) {
  const int needed = static_cast<int>(colors.size()) + offset;
  int size = 2;
  while (size < needed) size *= 2;
  std::vector<GifColorType> c(size, GifColorType{reserved.r, reserved.g, reserved.b});
  for (size_t i = 0; i < colors.size(); ++i) c[i + offset] = {colors[i].r, colors[i].g, colors[i].b};
  std::unique_ptr<ColorMapObject, MapFree> m(GifMakeMapObject(size, c.data()));
  if (!m) throw Error(ErrorKind::Internal, "write_gif: out of memory for a colour map");
  return m;
}

// One frame ready for indexing: RGB composited over the matte, and the opaque mask (transparent mode).
struct Prepared {
  std::vector<uint8_t> rgb, mask;
};

Prepared prepare(const imageio::ImageRgba8& f, const GifOptions& o) {
  Prepared p;
  if (!o.transparent) {
    p.rgb = composite_over(f, o.background);
    return p;
  }
  // Opaque pixels are composited over the matte colour; their alpha is then dropped.
  const size_t n = static_cast<size_t>(f.width) * f.height;
  p.mask.resize(n);
  for (size_t i = 0; i < n; ++i) p.mask[i] = f.pixels[4 * i + 3] >= 128;
  p.rgb = composite_over(f, o.background);
  return p;
}

void check(int status, int err, const std::string& path, const char* what) {
  if (status == GIF_ERROR)
    throw input_error(path, str_cat("cannot write GIF (", what, "): ", GifErrorString(err)));
}

}  // namespace

void write_gif(const std::string& path, const std::vector<imageio::ImageRgba8>& frames, const GifOptions& o) {
  check_frames(frames, "write_gif", path);
  check_fps(o.fps, "write_gif");
  if (o.fps > 50)
    throw usage_error(str_cat("write_gif: ", path, ": fps ", o.fps,
                              " is above 50 (GIF delays are whole centiseconds and players show delays under 2 cs as 10 cs)"));
  if (o.loop < 0 || o.loop > 65536) throw usage_error(str_cat("write_gif: loop must be in 0..65536, got ", o.loop));
  const int w = frames[0].width, h = frames[0].height;
  if (w > 65535 || h > 65535) throw usage_error(str_cat("write_gif: ", path, ": ", w, "x", h, " is larger than GIF allows"));
  const size_t n = static_cast<size_t>(w) * h;
  const int offset = o.transparent ? 1 : 0;  // index 0 is the transparent colour
  const int max_colors = 256 - offset;

  std::vector<Prepared> prepared;
  prepared.reserve(frames.size());
  for (const auto& f : frames) prepared.push_back(prepare(f, o));
  auto mask_of = [&](const Prepared& p) { return p.mask.empty() ? nullptr : p.mask.data(); };

  // Indices per frame, in the file's numbering (palette entry + offset).
  std::vector<std::vector<uint8_t>> indexed(frames.size());
  std::vector<Palette> palettes;
  if (o.palette == GifPalette::Global) {
    ColorHistogram hist;
    for (const auto& p : prepared) hist.add(p.rgb.data(), mask_of(p), n);
    palettes.push_back(hist.palette(max_colors));
    PaletteMapper mapper(palettes[0]);
    for (size_t i = 0; i < frames.size(); ++i)
      indexed[i] = mapper.map(prepared[i].rgb.data(), mask_of(prepared[i]), w, h, o.dither, 0);
  } else {
    for (size_t i = 0; i < frames.size(); ++i) {
      ColorHistogram hist;
      hist.add(prepared[i].rgb.data(), mask_of(prepared[i]), n);
      palettes.push_back(hist.palette(max_colors));
      PaletteMapper mapper(palettes.back());
      indexed[i] = mapper.map(prepared[i].rgb.data(), mask_of(prepared[i]), w, h, o.dither, 0);
    }
  }
  if (offset)
    for (size_t i = 0; i < frames.size(); ++i)
      for (size_t k = 0; k < n; ++k)
        if (prepared[i].mask[k]) indexed[i][k] = static_cast<uint8_t>(indexed[i][k] + offset);
  prepared.clear();

  const std::vector<int64_t> cs = frame_boundaries(static_cast<int>(frames.size()), o.fps, 100);

  core::write_via_temp(path, [&](const std::string& tmp) {
    int err = 0;
    std::unique_ptr<GifFileType, GifCloser> gif(EGifOpenFileName(tmp.c_str(), false, &err));
    if (!gif) throw input_error(path, str_cat("cannot write output: ", GifErrorString(err)));
    EGifSetGifVersion(gif.get(), true);
    const bool global = o.palette == GifPalette::Global;
    auto global_map = global ? make_map(palettes[0].colors, offset, o.background) : nullptr;
    check(EGifPutScreenDesc(gif.get(), w, h, 8, 0, global_map.get()), gif->Error, path, "screen");
    if (o.loop != 1) {
      // NETSCAPE2.0: the count is the number of repeats after the first play (0 = forever).
      const int repeats = o.loop == 0 ? 0 : o.loop - 1;
      const unsigned char sub[3] = {1, static_cast<unsigned char>(repeats & 0xff),
                                    static_cast<unsigned char>((repeats >> 8) & 0xff)};
      check(EGifPutExtensionLeader(gif.get(), APPLICATION_EXT_FUNC_CODE), gif->Error, path, "loop");
      check(EGifPutExtensionBlock(gif.get(), 11, "NETSCAPE2.0"), gif->Error, path, "loop");
      check(EGifPutExtensionBlock(gif.get(), 3, sub), gif->Error, path, "loop");
      check(EGifPutExtensionTrailer(gif.get()), gif->Error, path, "loop");
    }
    for (size_t i = 0; i < frames.size(); ++i) {
      const auto& idx = indexed[i];
      // Opaque output with a global palette: write only the rectangle that changed since the
      // previous frame (the rest stays, disposal "do not dispose"). Otherwise whole frames that
      // replace the previous one (disposal "restore to background" clears to transparent).
      int x0 = 0, y0 = 0, x1 = w, y1 = h;
      if (i > 0 && !o.transparent && global) {
        const auto& prev = indexed[i - 1];
        x0 = w, y0 = h, x1 = 0, y1 = 0;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x)
            if (idx[static_cast<size_t>(y) * w + x] != prev[static_cast<size_t>(y) * w + x]) {
              x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
            }
        if (x1 <= x0) x0 = 0, y0 = 0, x1 = 1, y1 = 1;  // unchanged: a 1-pixel frame keeps the timing
      }
      GraphicsControlBlock gcb{};
      gcb.DisposalMode = o.transparent ? DISPOSE_BACKGROUND : DISPOSE_DO_NOT;
      gcb.UserInputFlag = false;
      gcb.DelayTime = static_cast<int>(cs[i + 1] - cs[i]);
      gcb.TransparentColor = o.transparent ? kTransparentIndex : NO_TRANSPARENT_COLOR;
      GifByteType ext[4];
      const size_t len = EGifGCBToExtension(&gcb, ext);
      check(EGifPutExtension(gif.get(), GRAPHICS_EXT_FUNC_CODE, static_cast<int>(len), ext), gif->Error, path,
            "frame timing");
      auto local_map = global ? nullptr : make_map(palettes[i].colors, offset, o.background);
      check(EGifPutImageDesc(gif.get(), x0, y0, x1 - x0, y1 - y0, false, local_map.get()), gif->Error, path,
            "frame header");
      std::vector<GifPixelType> line(x1 - x0);
      for (int y = y0; y < y1; ++y) {
        std::memcpy(line.data(), idx.data() + static_cast<size_t>(y) * w + x0, line.size());
        check(EGifPutLine(gif.get(), line.data(), static_cast<int>(line.size())), gif->Error, path, "pixels");
      }
    }
    GifFileType* raw = gif.release();
    if (EGifCloseFile(raw, &err) == GIF_ERROR)
      throw input_error(path, str_cat("cannot write output: ", GifErrorString(err)));
  });
}

}  // namespace aniclipart::video
