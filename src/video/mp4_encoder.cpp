// The MP4 encoder plugin (libaniclipart_mp4.so): H.264 through FFmpeg's libavformat/libavcodec
// and libx264, loaded by video::write_mp4 on first use (mp4_plugin.h) so that processes which never
// write MP4 do not load FFmpeg's ~120 shared libraries. Only aniclipart_encode_mp4 is exported.
#include "mp4_plugin.h"

extern "C" {
#include <libavutil/opt.h>
#include <libavutil/rational.h>
}

#include <cmath>
#include <cstring>
#include <memory>

#include "aniclipart/core/error.h"
#include "libav_handles.h"

namespace aniclipart::video {
namespace {

using libav::CodecFree;
using libav::FrameFree;
using libav::PacketFree;
using libav::SwsFree;

// Output context: closes the file (if opened) and frees the context.
struct OutputFree {
  void operator()(AVFormatContext* oc) const {
    if (oc->pb) avio_closep(&oc->pb);
    avformat_free_context(oc);
  }
};
struct DictFree {
  AVDictionary* d = nullptr;
  ~DictFree() { av_dict_free(&d); }
};

// Encodes checked frames and options into the file `tmp` (errors about the file name `path`).
void encode_mp4(const std::string& path, const std::string& tmp, const std::vector<imageio::ImageRgba8>& frames,
                const Mp4Options& o) {
  const int w = frames[0].width, h = frames[0].height;
  const int ew = w + (w & 1), eh = h + (h & 1);  // padded to even: one column right, one row bottom
  const AVRational rate = av_d2q(o.fps, 1000000);
  if (rate.num <= 0 || rate.den <= 0) throw usage_error(str_cat("write_mp4: cannot represent fps ", o.fps));
  const AVRational tb{rate.den, rate.num};

  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) throw Error(ErrorKind::Internal, "write_mp4: this libavcodec has no libx264 encoder");
  // x264 and libav print banners at "info" level; keep stderr for our own progress and errors.
  if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_ERROR);

  {
    AVFormatContext* raw_oc = nullptr;
    int rc = avformat_alloc_output_context2(&raw_oc, nullptr, "mp4", tmp.c_str());
    if (rc < 0 || !raw_oc) throw Error(ErrorKind::Internal, "write_mp4: no mp4 muxer: " + libav::error_text(rc));
    std::unique_ptr<AVFormatContext, OutputFree> oc(raw_oc);
    AVStream* st = avformat_new_stream(oc.get(), nullptr);
    if (!st) throw Error(ErrorKind::Internal, "write_mp4: out of memory");
    std::unique_ptr<AVCodecContext, CodecFree> c(avcodec_alloc_context3(codec));
    if (!c) throw Error(ErrorKind::Internal, "write_mp4: out of memory");
    c->width = ew;
    c->height = eh;
    c->pix_fmt = AV_PIX_FMT_YUV420P;
    c->time_base = tb;
    c->framerate = rate;
    c->sample_aspect_ratio = AVRational{1, 1};
    c->gop_size = o.keyframe_interval > 0 ? o.keyframe_interval : std::max(1, static_cast<int>(std::lround(2 * o.fps)));
    c->color_range = AVCOL_RANGE_MPEG;
    c->colorspace = AVCOL_SPC_BT709;
    c->color_primaries = AVCOL_PRI_BT709;
    c->color_trc = AVCOL_TRC_BT709;
    if (oc->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    DictFree copts;
    av_dict_set(&copts.d, "preset", o.preset.c_str(), 0);
    av_dict_set(&copts.d, "crf", std::to_string(o.crf).c_str(), 0);
    rc = avcodec_open2(c.get(), codec, &copts.d);
    if (rc < 0) throw Error(ErrorKind::Internal, "write_mp4: cannot open libx264: " + libav::error_text(rc));
    rc = avcodec_parameters_from_context(st->codecpar, c.get());
    if (rc < 0) throw Error(ErrorKind::Internal, "write_mp4: " + libav::error_text(rc));
    st->time_base = tb;
    st->avg_frame_rate = rate;
    st->r_frame_rate = rate;

    rc = avio_open(&oc->pb, tmp.c_str(), AVIO_FLAG_WRITE);
    if (rc < 0) throw input_error(path, "cannot write output: " + libav::error_text(rc));
    DictFree mopts;
    av_dict_set(&mopts.d, "movflags", "+faststart", 0);
    rc = avformat_write_header(oc.get(), &mopts.d);
    if (rc < 0) throw input_error(path, "cannot write MP4 header: " + libav::error_text(rc));

    std::unique_ptr<SwsContext, SwsFree> sws(sws_getContext(ew, eh, AV_PIX_FMT_RGB24, ew, eh, AV_PIX_FMT_YUV420P,
                                                             SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INP,
                                                             nullptr, nullptr, nullptr));
    if (!sws) throw Error(ErrorKind::Internal, "write_mp4: cannot create the RGB→YUV converter");
    // Full-range RGB in, BT.709 limited-range YUV out (matching the tags above).
    sws_setColorspaceDetails(sws.get(), sws_getCoefficients(SWS_CS_ITU709), 1, sws_getCoefficients(SWS_CS_ITU709), 0,
                             0, 1 << 16, 1 << 16);

    std::unique_ptr<AVFrame, FrameFree> frame(av_frame_alloc());
    std::unique_ptr<AVPacket, PacketFree> pkt(av_packet_alloc());
    if (!frame || !pkt) throw Error(ErrorKind::Internal, "write_mp4: out of memory");
    frame->format = AV_PIX_FMT_YUV420P;
    frame->width = ew;
    frame->height = eh;
    frame->color_range = AVCOL_RANGE_MPEG;
    frame->colorspace = AVCOL_SPC_BT709;
    rc = av_frame_get_buffer(frame.get(), 0);
    if (rc < 0) throw Error(ErrorKind::Internal, "write_mp4: " + libav::error_text(rc));

    auto drain = [&]() {
      while (true) {
        const int r = avcodec_receive_packet(c.get(), pkt.get());
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
        if (r < 0) throw Error(ErrorKind::Internal, "write_mp4: encoding failed: " + libav::error_text(r));
        av_packet_rescale_ts(pkt.get(), c->time_base, st->time_base);
        pkt->stream_index = st->index;
        const int wr = av_interleaved_write_frame(oc.get(), pkt.get());
        if (wr < 0) throw input_error(path, "cannot write output: " + libav::error_text(wr));
      }
    };

    std::vector<uint8_t> rgb(static_cast<size_t>(ew) * eh * 3);
    for (size_t i = 0; i < frames.size(); ++i) {
      const std::vector<uint8_t> over = composite_over(frames[i], o.background);
      for (int y = 0; y < eh; ++y)
        for (int x = 0; x < ew; ++x) {
          uint8_t* d = rgb.data() + (static_cast<size_t>(y) * ew + x) * 3;
          if (x < w && y < h) {
            std::memcpy(d, over.data() + (static_cast<size_t>(y) * w + x) * 3, 3);
          } else {
            d[0] = o.background.r, d[1] = o.background.g, d[2] = o.background.b;
          }
        }
      rc = av_frame_make_writable(frame.get());
      if (rc < 0) throw Error(ErrorKind::Internal, "write_mp4: " + libav::error_text(rc));
      const uint8_t* src[1] = {rgb.data()};
      const int src_stride[1] = {ew * 3};
      sws_scale(sws.get(), src, src_stride, 0, eh, frame->data, frame->linesize);
      frame->pts = static_cast<int64_t>(i);
      rc = avcodec_send_frame(c.get(), frame.get());
      if (rc < 0) throw Error(ErrorKind::Internal, "write_mp4: encoding failed: " + libav::error_text(rc));
      drain();
    }
    rc = avcodec_send_frame(c.get(), nullptr);
    if (rc < 0) throw Error(ErrorKind::Internal, "write_mp4: encoding failed: " + libav::error_text(rc));
    drain();
    rc = av_write_trailer(oc.get());
    if (rc < 0) throw input_error(path, "cannot write output: " + libav::error_text(rc));
    rc = avio_closep(&oc->pb);
    if (rc < 0) throw input_error(path, "cannot write output: " + libav::error_text(rc));
  }
}

}  // namespace
}  // namespace aniclipart::video

extern "C" __attribute__((visibility("default"))) void aniclipart_encode_mp4(
    const char* path, const char* tmp, const std::vector<aniclipart::imageio::ImageRgba8>* frames,
    const aniclipart::video::Mp4Options* options) {
  aniclipart::video::encode_mp4(path, tmp, *frames, *options);
}
