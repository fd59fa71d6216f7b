#include "maps/image_codec.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstring>
#include <limits>

namespace locstudio {

namespace {

// Largest image decoded: a crafted PNG header must not make us allocate
// gigabytes (engine/io/image_io.cpp reads files through here).
constexpr long long kMaxPixels = 1LL << 27;
constexpr int kMaxSide = 1 << 16;

// Width and height from a PNG's IHDR chunk (PNG spec, section 11.2.2).
bool PngSize(std::string_view bytes, long long* width, long long* height) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 24 || std::memcmp(bytes.data(), kSignature, 8) != 0) return false;
  auto be32 = [&](std::size_t at) {
    long long v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  *width = be32(16);
  *height = be32(20);
  return true;
}

// OpenCV's B,G,R[,A] or grey pixels -> RGB or grey, alpha dropped.
template <typename T>
void FromBgr(const cv::Mat& m, Image* image) {
  const int in_ch = m.channels();
  T* out = reinterpret_cast<T*>(image->data.data());
  for (int r = 0; r < m.rows; ++r) {
    const T* in = m.ptr<T>(r);
    for (int c = 0; c < m.cols; ++c, in += in_ch) {
      if (image->channels == 1) {
        *out++ = in[0];
      } else {
        *out++ = in[2];
        *out++ = in[1];
        *out++ = in[0];
      }
    }
  }
}

template <typename T>
cv::Mat ToBgr(const Image& image, int cv_type) {
  cv::Mat m(image.height, image.width, cv_type);
  const T* in = reinterpret_cast<const T*>(image.data.data());
  for (int r = 0; r < m.rows; ++r) {
    T* out = m.ptr<T>(r);
    for (int c = 0; c < m.cols; ++c, in += image.channels) {
      if (image.channels == 1) {
        *out++ = in[0];
      } else {
        *out++ = in[2];
        *out++ = in[1];
        *out++ = in[0];
      }
    }
  }
  return m;
}

}  // namespace

Expected<std::string> EncodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.width > kMaxSide || image.height > kMaxSide) {
    return InvalidArgument("cannot encode an image of " + std::to_string(image.width) + " x " +
                           std::to_string(image.height) + " pixels");
  }
  if (image.type == PixelType::kF32) return Unsupported("PNG cannot hold float pixels");
  if (image.channels != 1 && image.channels != 3) {
    return InvalidArgument("expected 1 or 3 channels, got " + std::to_string(image.channels));
  }
  const std::size_t expected =
      static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * image.BytesPerPixel();
  if (image.data.size() != expected) {
    return InvalidArgument("image buffer holds " + std::to_string(image.data.size()) + " bytes, expected " +
                           std::to_string(expected));
  }
  const bool u8 = image.type == PixelType::kU8;
  const int cv_type = u8 ? CV_MAKETYPE(CV_8U, image.channels) : CV_MAKETYPE(CV_16U, image.channels);
  const cv::Mat m = u8 ? ToBgr<std::uint8_t>(image, cv_type) : ToBgr<std::uint16_t>(image, cv_type);
  std::vector<uchar> encoded;
  try {
    if (!cv::imencode(".png", m, encoded)) return IoError("PNG encoding failed");
  } catch (const cv::Exception& e) {
    return IoError(std::string("PNG encoding failed: ") + e.what());
  }
  return std::string(encoded.begin(), encoded.end());
}

Expected<Image> DecodeImage(std::string_view bytes, const std::string& what) {
  if (bytes.empty()) return ParseError(what, 0, "expected an image, got no bytes");
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    return ParseError(what, 0, "expected an image under 2 GiB, got " + std::to_string(bytes.size()) + " bytes");
  }
  long long w = 0, h = 0;
  if (PngSize(bytes, &w, &h) && (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide || w * h > kMaxPixels)) {
    return ParseError(what, 0, "PNG of " + std::to_string(w) + " x " + std::to_string(h) + " pixels is too large");
  }
  cv::Mat decoded;
  try {
    const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
    decoded = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return ParseError(what, 0, std::string("cannot decode image: ") + e.what());
  }
  if (decoded.empty()) return ParseError(what, 0, "expected an image (PNG, JPEG, ...), got undecodable data");
  if (decoded.depth() != CV_8U && decoded.depth() != CV_16U) {
    return Unsupported(what + ": unsupported pixel depth (expected 8 or 16 bits per channel)");
  }
  if (decoded.channels() != 1 && decoded.channels() != 3 && decoded.channels() != 4) {
    return Unsupported(what + ": unsupported channel count " + std::to_string(decoded.channels()));
  }
  Image image;
  image.width = decoded.cols;
  image.height = decoded.rows;
  image.channels = decoded.channels() == 1 ? 1 : 3;
  image.type = decoded.depth() == CV_8U ? PixelType::kU8 : PixelType::kU16;
  image.data.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                    image.BytesPerPixel());
  if (image.type == PixelType::kU8) {
    FromBgr<std::uint8_t>(decoded, &image);
  } else {
    FromBgr<std::uint16_t>(decoded, &image);
  }
  return image;
}

}  // namespace locstudio
