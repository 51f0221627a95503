#include "aniclipart/imageio/png.h"

#include <png.h>

#include <csetjmp>
#include <cstring>
#include <fstream>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"

namespace aniclipart::imageio {
namespace {

void write_to_string(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), n);
}
void flush_nothing(png_structp) {}

void png_error_to_message(png_structp png, png_const_charp text) {
  if (auto* m = static_cast<std::string*>(png_get_error_ptr(png))) *m = text ? text : "";
  png_longjmp(png, 1);
}
void png_ignore_warning(png_structp, png_const_charp) {}

struct ReadCursor {
  const std::string* bytes;
  size_t pos;
};
void read_from_string(png_structp png, png_bytep data, png_size_t n) {
  auto* c = static_cast<ReadCursor*>(png_get_io_ptr(png));
  if (c->pos + n > c->bytes->size()) png_error(png, "truncated PNG data");
  std::memcpy(data, c->bytes->data() + c->pos, n);
  c->pos += n;
}

}  // namespace

std::string encode_png(const ImageRgba8& image) {
  ANICLIPART_CHECK(image.width > 0 && image.height > 0 &&
                       image.pixels.size() == static_cast<size_t>(image.width) * image.height * 4,
                   "image must be width·height·4 bytes with a positive size");
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw Error(ErrorKind::Internal, "libpng: out of memory");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error(ErrorKind::Internal, "libpng: encoding failed");
  }
  png_set_write_fn(png, &out, write_to_string, flush_nothing);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, const_cast<png_bytep>(image.pixels.data() + static_cast<size_t>(y) * image.width * 4));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

namespace {
std::string base64(const std::string& bytes) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out.push_back(kAlphabet[(v >> k) & 63]);
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(two ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

}  // namespace

std::string png_data_uri(const ImageRgba8& image) { return "data:image/png;base64," + base64(encode_png(image)); }

void write_png(const std::string& path, const ImageRgba8& image) { core::write_file_atomic(path, encode_png(image)); }

ImageRgba8 read_png(const std::string& path) { return decode_png(core::read_file(path), path); }

bool is_png_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[8];
  return in.read(sig, 8) && png_sig_cmp(reinterpret_cast<png_const_bytep>(sig), 0, 8) == 0;
}

ImageRgba8 decode_png(const std::string& bytes, const std::string& path, double max_pixels) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    throw input_error(path, "not a PNG file");
  // libpng's messages go into the error (not to stderr); its warnings are dropped.
  std::string message;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &message, png_error_to_message, png_ignore_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw Error(ErrorKind::Internal, "libpng: out of memory");
  }
  ImageRgba8 img;
  std::vector<png_bytep> rows;
  ReadCursor cursor{&bytes, 0};
  volatile bool too_big = false;  // set before png_error: read after the longjmp
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    if (too_big) throw input_error(path, str_cat("the image is above the limit of ", max_pixels, " pixels"));
    throw input_error(path, message.empty() ? std::string("corrupt PNG file") : "corrupt PNG file: " + message);
  }
  png_set_read_fn(png, &cursor, read_from_string);
  png_set_user_limits(png, 1 << 15, 1 << 15);
  png_read_info(png, info);
  if (static_cast<double>(png_get_image_width(png, info)) * png_get_image_height(png, info) > max_pixels) {
    too_big = true;
    png_error(png, "too big");
  }
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  img.width = static_cast<int>(png_get_image_width(png, info));
  img.height = static_cast<int>(png_get_image_height(png, info));
  img.pixels.resize(static_cast<size_t>(img.width) * img.height * 4);
  rows.resize(img.height);
  for (int y = 0; y < img.height; ++y) rows[y] = img.pixels.data() + static_cast<size_t>(y) * img.width * 4;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return img;
}

}  // namespace aniclipart::imageio
