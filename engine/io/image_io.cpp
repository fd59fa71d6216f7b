#include "engine/io/image_io.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstring>
#include <limits>
#include <vector>

#include "engine/core/file_util.h"

namespace locstudio {

namespace {

// Largest image we decode or encode: a crafted header must not make us
// allocate gigabytes.
constexpr long long kMaxPixels = 1LL << 27;  // 134 Mpx
constexpr int kMaxSide = 1 << 16;

// Width and height from a PNG's IHDR chunk (PNG spec, section 11.2.2), when
// `bytes` starts with a PNG signature.
bool PngSize(const std::string& bytes, long long* width, long long* height) {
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

// Copies OpenCV's interleaved B,G,R[,A] (or grey) pixels into an RGB (or
// grey) Image, dropping alpha.
template <typename T>
void CopyPixels(const cv::Mat& m, Image* image) {
  const int in_ch = m.channels();
  const int out_ch = image->channels;
  T* out = reinterpret_cast<T*>(image->data.data());
  for (int r = 0; r < m.rows; ++r) {
    const T* in = m.ptr<T>(r);
    for (int c = 0; c < m.cols; ++c, in += in_ch, out += out_ch) {
      if (out_ch == 1) {
        out[0] = in[0];
      } else {
        out[0] = in[2];
        out[1] = in[1];
        out[2] = in[0];
      }
    }
  }
}

Expected<Image> FromMat(const cv::Mat& m, const std::string& path) {
  const int depth = m.depth();
  if (depth != CV_8U && depth != CV_16U) {
    return Unsupported(path + ": unsupported pixel depth (expected 8 or 16 bits per channel)");
  }
  if (m.channels() != 1 && m.channels() != 3 && m.channels() != 4) {
    return Unsupported(path + ": unsupported channel count " + std::to_string(m.channels()) + " (expected 1, 3 or 4)");
  }
  Image image;
  image.width = m.cols;
  image.height = m.rows;
  image.channels = m.channels() == 1 ? 1 : 3;
  image.type = depth == CV_8U ? PixelType::kU8 : PixelType::kU16;
  image.data.resize(static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(m.rows) * image.BytesPerPixel());
  if (depth == CV_8U) {
    CopyPixels<std::uint8_t>(m, &image);
  } else {
    CopyPixels<std::uint16_t>(m, &image);
  }
  return image;
}

// The Image as an OpenCV matrix in OpenCV's channel order (BGR).
template <typename T>
cv::Mat ToMat(const Image& image, int cv_type) {
  cv::Mat m(image.height, image.width, cv_type);
  const T* in = reinterpret_cast<const T*>(image.data.data());
  const int ch = image.channels;
  for (int r = 0; r < m.rows; ++r) {
    T* out = m.ptr<T>(r);
    for (int c = 0; c < m.cols; ++c, in += ch, out += ch) {
      if (ch == 1) {
        out[0] = in[0];
      } else {
        out[0] = in[2];
        out[1] = in[1];
        out[2] = in[0];
      }
    }
  }
  return m;
}

}  // namespace

Expected<Image> ReadImage(const std::string& path) {
  LS_ASSIGN_OR_RETURN(const std::string bytes, ReadFileToString(path));
  if (bytes.empty()) return ParseError(path, 0, "expected an image file, got an empty file");
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    return ParseError(path, 0, "expected an image file under 2 GiB, got " + std::to_string(bytes.size()) + " bytes");
  }
  long long w = 0, h = 0;
  if (PngSize(bytes, &w, &h) && (w <= 0 || h <= 0 || w > kMaxSide || h > kMaxSide || w * h > kMaxPixels)) {
    return ParseError(path, 0,
                      "expected a PNG of at most " + std::to_string(kMaxSide) + " pixels a side, got " +
                          std::to_string(w) + " x " + std::to_string(h));
  }
  try {
    const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
    const cv::Mat decoded = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
    if (decoded.empty()) return ParseError(path, 0, "expected an image (PNG, JPEG, ...), got undecodable data");
    return FromMat(decoded, path);
  } catch (const cv::Exception& e) {
    return ParseError(path, 0, std::string("cannot decode image: ") + e.what());
  }
}

Status WritePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.width > kMaxSide || image.height > kMaxSide) {
    return InvalidArgument(path + ": cannot write an image of " + std::to_string(image.width) + " x " +
                           std::to_string(image.height) + " pixels");
  }
  if (image.type == PixelType::kF32) return Unsupported(path + ": PNG cannot hold float pixels");
  if (image.channels != 1 && image.channels != 3) {
    return InvalidArgument(path + ": expected 1 or 3 channels, got " + std::to_string(image.channels));
  }
  const std::size_t expected =
      static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * image.BytesPerPixel();
  if (image.data.size() != expected) {
    return InvalidArgument(path + ": image buffer holds " + std::to_string(image.data.size()) + " bytes, expected " +
                           std::to_string(expected));
  }
  std::vector<uchar> encoded;
  try {
    const int type = CV_MAKETYPE(image.type == PixelType::kU8 ? CV_8U : CV_16U, image.channels);
    const cv::Mat m =
        image.type == PixelType::kU8 ? ToMat<std::uint8_t>(image, type) : ToMat<std::uint16_t>(image, type);
    if (!cv::imencode(".png", m, encoded)) return IoError(path + ": PNG encoding failed");
  } catch (const cv::Exception& e) {
    return IoError(path + ": PNG encoding failed: " + e.what());
  }
  return WriteFileAtomic(path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

ImageLoader MakeFileImageLoader() {
  return [](const std::string& path) { return ReadImage(path); };
}

}  // namespace locstudio
