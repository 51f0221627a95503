#include "aniclipart/video/probe.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}
#include <webp/decode.h>
#include <webp/demux.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>

#include "aniclipart/core/atomic_file.h"
#include "aniclipart/core/error.h"
#include "libav_handles.h"

namespace aniclipart::video {
namespace {

using libav::CodecFree;
using libav::FrameFree;
using libav::PacketFree;
using libav::SwsFree;

bool any_transparent(const imageio::ImageRgba8& f) {
  for (size_t i = 3; i < f.pixels.size(); i += 4)
    if (f.pixels[i] != 255) return true;
  return false;
}

struct AnimDecoderDelete {
  void operator()(WebPAnimDecoder* d) const { WebPAnimDecoderDelete(d); }
};

// Animated (or still) WebP through libwebp's animation decoder: libavcodec 59 cannot decode
// animated WebP.
DecodedVideo decode_webp(const std::string& path, const std::string& bytes, bool keep) {
  WebPData data{reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()};
  WebPAnimDecoderOptions opt;
  if (!WebPAnimDecoderOptionsInit(&opt)) throw Error(ErrorKind::Internal, "probe_video: libwebp version mismatch");
  opt.color_mode = MODE_RGBA;
  opt.use_threads = 0;
  std::unique_ptr<WebPAnimDecoder, AnimDecoderDelete> dec(WebPAnimDecoderNew(&data, &opt));
  if (!dec) throw input_error(path, "not a valid WebP file");
  WebPAnimInfo ai;
  if (!WebPAnimDecoderGetInfo(dec.get(), &ai)) throw input_error(path, "not a valid WebP file");
  DecodedVideo out;
  VideoInfo& v = out.info;
  v.width = static_cast<int>(ai.canvas_width);
  v.height = static_cast<int>(ai.canvas_height);
  v.codec = "webp";
  v.pixel_format = "rgba";
  v.loop = static_cast<int>(ai.loop_count);
  int prev_ms = 0;
  while (WebPAnimDecoderHasMoreFrames(dec.get())) {
    uint8_t* buf = nullptr;
    int end_ms = 0;
    if (!WebPAnimDecoderGetNext(dec.get(), &buf, &end_ms))
      throw input_error(path, str_cat("cannot decode WebP frame ", v.frame_count));
    imageio::ImageRgba8 f;
    f.width = v.width;
    f.height = v.height;
    f.pixels.assign(buf, buf + static_cast<size_t>(v.width) * v.height * 4);
    v.has_alpha = v.has_alpha || any_transparent(f);
    v.timestamps.push_back(prev_ms / 1000.0);
    v.durations.push_back((end_ms - prev_ms) / 1000.0);
    prev_ms = end_ms;
    ++v.frame_count;
    if (keep) out.frames.push_back(std::move(f));
  }
  if (v.frame_count == 0) throw input_error(path, "the WebP file has no frames");
  return out;
}

struct InputClose {
  void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};

DecodedVideo decode_av(const std::string& path, bool keep) {
  if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_ERROR);
  AVFormatContext* raw = nullptr;
  int rc = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
  if (rc < 0) throw input_error(path, "cannot open as a video: " + libav::error_text(rc));
  std::unique_ptr<AVFormatContext, InputClose> fmt(raw);
  rc = avformat_find_stream_info(fmt.get(), nullptr);
  if (rc < 0) throw input_error(path, "cannot read the stream information: " + libav::error_text(rc));
  const int si = av_find_best_stream(fmt.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (si < 0) throw input_error(path, "has no video stream");
  AVStream* st = fmt->streams[si];
  const AVCodec* codec = avcodec_find_decoder(st->codecpar->codec_id);
  if (!codec) throw input_error(path, str_cat("no decoder for codec ", avcodec_get_name(st->codecpar->codec_id)));
  std::unique_ptr<AVCodecContext, CodecFree> c(avcodec_alloc_context3(codec));
  if (!c) throw Error(ErrorKind::Internal, "probe_video: out of memory");
  rc = avcodec_parameters_to_context(c.get(), st->codecpar);
  if (rc < 0) throw input_error(path, "bad codec parameters: " + libav::error_text(rc));
  rc = avcodec_open2(c.get(), codec, nullptr);
  if (rc < 0) throw input_error(path, "cannot open the decoder: " + libav::error_text(rc));

  DecodedVideo out;
  VideoInfo& v = out.info;
  v.codec = avcodec_get_name(st->codecpar->codec_id);
  const char* pf = av_get_pix_fmt_name(static_cast<AVPixelFormat>(st->codecpar->format));
  v.pixel_format = pf ? pf : "unknown";
  v.width = st->codecpar->width;
  v.height = st->codecpar->height;
  const double tb = av_q2d(st->time_base);
  int64_t first_pts = AV_NOPTS_VALUE;
  std::vector<int64_t> pts, dur;

  std::unique_ptr<AVFrame, FrameFree> frame(av_frame_alloc());
  std::unique_ptr<AVPacket, PacketFree> pkt(av_packet_alloc());
  std::unique_ptr<SwsContext, SwsFree> sws;
  auto take = [&]() {
    while (true) {
      const int r = avcodec_receive_frame(c.get(), frame.get());
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      if (r < 0) throw input_error(path, str_cat("cannot decode frame ", v.frame_count, ": ", libav::error_text(r)));
      int64_t t = frame->best_effort_timestamp;
      if (t == AV_NOPTS_VALUE) t = pts.empty() ? 0 : pts.back() + (dur.back() > 0 ? dur.back() : 1);
      if (first_pts == AV_NOPTS_VALUE) first_pts = t;
      pts.push_back(t);
      dur.push_back(frame->pkt_duration);
      if (v.frame_count == 0) {
        v.width = frame->width;
        v.height = frame->height;
        const char* name = av_get_pix_fmt_name(static_cast<AVPixelFormat>(frame->format));
        if (name) v.pixel_format = name;
      }
      imageio::ImageRgba8 img;
      img.width = frame->width;
      img.height = frame->height;
      img.pixels.resize(static_cast<size_t>(img.width) * img.height * 4);
      sws.reset(sws_getCachedContext(sws.release(), frame->width, frame->height,
                                     static_cast<AVPixelFormat>(frame->format), img.width, img.height,
                                     AV_PIX_FMT_RGBA, SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr,
                                     nullptr, nullptr));
      if (!sws) throw input_error(path, "cannot convert its pixel format to RGBA");
      const AVPixFmtDescriptor* desc = av_pix_fmt_desc_get(static_cast<AVPixelFormat>(frame->format));
      if (desc && !(desc->flags & AV_PIX_FMT_FLAG_RGB) && !(desc->flags & AV_PIX_FMT_FLAG_PAL)) {
        // YUV: the stream's own matrix (SWS_CS_* share AVColorSpace's numbers) and range.
        int cs = frame->colorspace;
        if (cs == AVCOL_SPC_UNSPECIFIED || cs == AVCOL_SPC_RGB || cs > AVCOL_SPC_BT2020_CL) cs = SWS_CS_DEFAULT;
        const int full = frame->color_range == AVCOL_RANGE_JPEG ? 1 : 0;
        sws_setColorspaceDetails(sws.get(), sws_getCoefficients(cs), full, sws_getCoefficients(SWS_CS_DEFAULT), 1, 0,
                                 1 << 16, 1 << 16);
      }
      uint8_t* dst[1] = {img.pixels.data()};
      const int dst_stride[1] = {img.width * 4};
      sws_scale(sws.get(), frame->data, frame->linesize, 0, frame->height, dst, dst_stride);
      v.has_alpha = v.has_alpha || any_transparent(img);
      ++v.frame_count;
      if (keep) out.frames.push_back(std::move(img));
      av_frame_unref(frame.get());
    }
  };
  while ((rc = av_read_frame(fmt.get(), pkt.get())) >= 0) {
    if (pkt->stream_index == si) {
      const int r = avcodec_send_packet(c.get(), pkt.get());
      av_packet_unref(pkt.get());
      if (r < 0 && r != AVERROR(EAGAIN)) throw input_error(path, "corrupt video data: " + libav::error_text(r));
      take();
    } else {
      av_packet_unref(pkt.get());
    }
  }
  if (rc != AVERROR_EOF) throw input_error(path, "cannot read: " + libav::error_text(rc));
  avcodec_send_packet(c.get(), nullptr);
  take();
  if (v.frame_count == 0) throw input_error(path, "has no decodable video frames");
  for (size_t i = 0; i < pts.size(); ++i) {
    v.timestamps.push_back((pts[i] - first_pts) * tb);
    int64_t d = dur[i];
    if (d <= 0 && i + 1 < pts.size()) d = pts[i + 1] - pts[i];
    v.durations.push_back(d > 0 ? d * tb : 0.0);
  }
  return out;
}

DecodedVideo decode(const std::string& path, bool keep) {
  // The first 12 bytes tell WebP (RIFF....WEBP) from everything libavformat reads.
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(path, std::string("cannot open file: ") + std::strerror(errno));
  char head[12] = {0};
  in.read(head, sizeof head);
  const bool webp = in.gcount() == 12 && std::memcmp(head, "RIFF", 4) == 0 && std::memcmp(head + 8, "WEBP", 4) == 0;
  in.close();
  if (webp) return decode_webp(path, core::read_file(path), keep);
  return decode_av(path, keep);
}

}  // namespace

double VideoInfo::duration() const {
  double s = 0;
  for (double d : durations) s += d;
  return s;
}

VideoInfo probe_video(const std::string& path) { return decode(path, false).info; }

std::vector<imageio::ImageRgba8> decode_frames(const std::string& path) { return std::move(decode(path, true).frames); }

DecodedVideo decode_video(const std::string& path) { return decode(path, true); }

}  // namespace aniclipart::video
