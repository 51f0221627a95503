#include "aniclipart/imageio/decode_image.h"

#include <gif_lib.h>
#include <jpeglib.h>
#include <webp/decode.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>

#include "aniclipart/core/error.h"

namespace aniclipart::imageio {
namespace {

bool starts_with(const std::string& s, const char* magic, size_t n, size_t at = 0) {
  return s.size() >= at + n && std::memcmp(s.data() + at, magic, n) == 0;
}

void check_size(double w, double h, double max_pixels, const std::string& name) {
  if (!(w > 0 && h > 0)) throw input_error(name, "the image has no pixels");
  if (w * h > max_pixels)
    throw input_error(name, str_cat("the image is ", static_cast<long long>(w), " x ", static_cast<long long>(h),
                                    " pixels, above the limit of ", max_pixels));
}

// ---- JPEG (libjpeg-turbo's libjpeg API; errors longjmp back here) ----

struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void jpeg_fail(j_common_ptr info) {
  auto* e = reinterpret_cast<JpegError*>(info->err);
  (*info->err->format_message)(info, e->message);
  std::longjmp(e->jump, 1);
}
void jpeg_quiet(j_common_ptr, int) {}

ImageRgba8 decode_jpeg(const std::string& bytes, const std::string& name, double max_pixels) {
  jpeg_decompress_struct info;
  JpegError err;
  info.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = jpeg_fail;
  err.mgr.emit_message = jpeg_quiet;
  err.message[0] = 0;
  ImageRgba8 img;
  std::vector<unsigned char> row;
  // Everything that must outlive a longjmp is declared above; nothing with a destructor is created
  // between setjmp and the end of decoding except through these.
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&info);
    throw input_error(name, str_cat("corrupt JPEG data: ", err.message));
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&info, TRUE);
  const bool cmyk = info.jpeg_color_space == JCS_CMYK || info.jpeg_color_space == JCS_YCCK;
  info.out_color_space = cmyk ? JCS_CMYK : (info.num_components == 1 ? JCS_GRAYSCALE : JCS_RGB);
  if (static_cast<double>(info.image_width) * info.image_height > max_pixels) {
    const double w = info.image_width, h = info.image_height;
    jpeg_destroy_decompress(&info);
    check_size(w, h, max_pixels, name);
  }
  jpeg_start_decompress(&info);
  img.width = static_cast<int>(info.output_width);
  img.height = static_cast<int>(info.output_height);
  const int nc = info.output_components;
  img.pixels.resize(static_cast<size_t>(img.width) * img.height * 4);
  row.resize(static_cast<size_t>(img.width) * nc);
  // Adobe writes CMYK JPEGs inverted (the common case, marked by its APP14 segment).
  const bool inverted = info.saw_Adobe_marker;
  while (info.output_scanline < info.output_height) {
    const size_t y = info.output_scanline;
    unsigned char* rp = row.data();
    jpeg_read_scanlines(&info, &rp, 1);
    uint8_t* out = img.pixels.data() + y * img.width * 4;
    for (int x = 0; x < img.width; ++x, out += 4) {
      const unsigned char* s = row.data() + static_cast<size_t>(x) * nc;
      if (nc == 1) {
        out[0] = out[1] = out[2] = s[0];
      } else if (nc == 4) {
        int c = s[0], m = s[1], yy = s[2], k = s[3];
        if (!inverted) c = 255 - c, m = 255 - m, yy = 255 - yy, k = 255 - k;
        out[0] = static_cast<uint8_t>(c * k / 255), out[1] = static_cast<uint8_t>(m * k / 255);
        out[2] = static_cast<uint8_t>(yy * k / 255);
      } else {
        out[0] = s[0], out[1] = s[1], out[2] = s[2];
      }
      out[3] = 255;
    }
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return img;
}

// ---- GIF (giflib) ----

struct GifCursor {
  const std::string* bytes;
  size_t pos;
};
int gif_read(GifFileType* gif, GifByteType* out, int n) {
  auto* c = static_cast<GifCursor*>(gif->UserData);
  const size_t take = std::min(static_cast<size_t>(n < 0 ? 0 : n), c->bytes->size() - c->pos);
  std::memcpy(out, c->bytes->data() + c->pos, take);
  c->pos += take;
  return static_cast<int>(take);
}

ImageRgba8 decode_gif(const std::string& bytes, const std::string& name, double max_pixels) {
  GifCursor cursor{&bytes, 0};
  int code = 0;
  GifFileType* gif = DGifOpen(&cursor, gif_read, &code);
  if (!gif) throw input_error(name, str_cat("corrupt GIF data: ", GifErrorString(code)));
  struct Closer {
    GifFileType* g;
    ~Closer() {
      int e = 0;
      DGifCloseFile(g, &e);
    }
  } closer{gif};
  check_size(gif->SWidth, gif->SHeight, max_pixels, name);
  if (DGifSlurp(gif) != GIF_OK && gif->ImageCount == 0)
    throw input_error(name, str_cat("corrupt GIF data: ", GifErrorString(gif->Error)));
  if (gif->ImageCount < 1) throw input_error(name, "the GIF has no frames");
  ImageRgba8 img;
  img.width = gif->SWidth;
  img.height = gif->SHeight;
  img.pixels.assign(static_cast<size_t>(img.width) * img.height * 4, 0);  // transparent screen
  const SavedImage& frame = gif->SavedImages[0];
  const ColorMapObject* map = frame.ImageDesc.ColorMap ? frame.ImageDesc.ColorMap : gif->SColorMap;
  if (!map) throw input_error(name, "the GIF has no colour table");
  GraphicsControlBlock gcb;
  gcb.TransparentColor = NO_TRANSPARENT_COLOR;
  DGifSavedExtensionToGCB(gif, 0, &gcb);
  const GifImageDesc& d = frame.ImageDesc;
  for (int y = 0; y < d.Height; ++y) {
    const int sy = d.Top + y;
    if (sy < 0 || sy >= img.height) continue;
    for (int x = 0; x < d.Width; ++x) {
      const int sx = d.Left + x;
      if (sx < 0 || sx >= img.width) continue;
      const int idx = frame.RasterBits[static_cast<size_t>(y) * d.Width + x];
      if (idx == gcb.TransparentColor || idx >= map->ColorCount) continue;
      uint8_t* o = img.pixels.data() + (static_cast<size_t>(sy) * img.width + sx) * 4;
      o[0] = map->Colors[idx].Red, o[1] = map->Colors[idx].Green, o[2] = map->Colors[idx].Blue, o[3] = 255;
    }
  }
  return img;
}

// ---- WebP (libwebp) ----

ImageRgba8 decode_webp(const std::string& bytes, const std::string& name, double max_pixels) {
  const auto* data = reinterpret_cast<const uint8_t*>(bytes.data());
  WebPBitstreamFeatures f;
  if (WebPGetFeatures(data, bytes.size(), &f) != VP8_STATUS_OK) throw input_error(name, "corrupt WebP data");
  if (f.has_animation) throw input_error(name, "animated WebP images are not supported as pictures");
  check_size(f.width, f.height, max_pixels, name);
  ImageRgba8 img;
  img.width = f.width;
  img.height = f.height;
  img.pixels.resize(static_cast<size_t>(f.width) * f.height * 4);
  if (!WebPDecodeRGBAInto(data, bytes.size(), img.pixels.data(), img.pixels.size(), img.width * 4))
    throw input_error(name, "corrupt WebP data");
  return img;
}

}  // namespace

ImageFormat sniff_image_format(const std::string& b) {
  if (starts_with(b, "\x89PNG\r\n\x1a\n", 8)) return ImageFormat::Png;
  if (starts_with(b, "\xff\xd8\xff", 3)) return ImageFormat::Jpeg;
  if (starts_with(b, "GIF87a", 6) || starts_with(b, "GIF89a", 6)) return ImageFormat::Gif;
  if (starts_with(b, "RIFF", 4) && starts_with(b, "WEBP", 4, 8)) return ImageFormat::Webp;
  if (starts_with(b, "\x1f\x8b", 2)) return ImageFormat::Svgz;
  size_t i = starts_with(b, "\xef\xbb\xbf", 3) ? 3 : 0;
  while (i < b.size() && (b[i] == ' ' || b[i] == '\t' || b[i] == '\r' || b[i] == '\n')) ++i;
  if (i < b.size() && b[i] == '<') return ImageFormat::Svg;
  return ImageFormat::Unknown;
}

const char* image_format_name(ImageFormat f) {
  switch (f) {
    case ImageFormat::Png: return "png";
    case ImageFormat::Jpeg: return "jpeg";
    case ImageFormat::Gif: return "gif";
    case ImageFormat::Webp: return "webp";
    case ImageFormat::Svg: return "svg";
    case ImageFormat::Svgz: return "svgz";
    case ImageFormat::Unknown: break;
  }
  return "unknown";
}

ImageRgba8 decode_raster_image(const std::string& bytes, const std::string& name, double max_pixels) {
  switch (sniff_image_format(bytes)) {
    case ImageFormat::Png: {
      return decode_png(bytes, name, max_pixels);
    }
    case ImageFormat::Jpeg: return decode_jpeg(bytes, name, max_pixels);
    case ImageFormat::Gif: return decode_gif(bytes, name, max_pixels);
    case ImageFormat::Webp: return decode_webp(bytes, name, max_pixels);
    default: break;
  }
  throw input_error(name, "not a PNG, JPEG, GIF or WebP image");
}

std::string gunzip(const std::string& bytes, const std::string& name, size_t max_bytes) {
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) throw Error(ErrorKind::Internal, "zlib: out of memory");
  std::string out;
  char buf[1 << 15];
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = static_cast<uInt>(bytes.size());
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    z.next_out = reinterpret_cast<Bytef*>(buf);
    z.avail_out = sizeof buf;
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) {
      inflateEnd(&z);
      throw input_error(name, "corrupt or truncated gzip data");
    }
    out.append(buf, sizeof buf - z.avail_out);
    if (out.size() > max_bytes) {
      inflateEnd(&z);
      throw input_error(name, str_cat("the gzip data inflates to more than ", max_bytes, " bytes"));
    }
    if (rc == Z_OK && z.avail_in == 0 && z.avail_out != 0) {
      inflateEnd(&z);
      throw input_error(name, "truncated gzip data");
    }
  }
  inflateEnd(&z);
  return out;
}

}  // namespace aniclipart::imageio
