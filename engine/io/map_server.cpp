#include "engine/io/map_server.h"

#include <yaml-cpp/yaml.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <set>
#include <vector>

#include "engine/core/file_util.h"
#include "engine/core/parse.h"
#include "engine/core/sha256.h"
#include "engine/core/yaml_emit.h"
#include "engine/core/yaml_keys.h"
#include "engine/io/map_publish.h"

namespace locstudio {
namespace {

constexpr long long kMaxSide = 1 << 16;
constexpr long long kMaxCells = 1LL << 28;
constexpr std::size_t kMaxYamlBytes = 1 << 20;

// A decoded image: interleaved channels, values 0..maxval, row 0 at the top.
struct RawImage {
  int width = 0;
  int height = 0;
  int channels = 1;  // 1 grey, 2 grey+alpha, 3 colour, 4 colour+alpha
  int maxval = 255;
  std::vector<std::uint16_t> data;
  bool has_alpha() const { return channels == 2 || channels == 4; }
};

std::string Num(double v) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof(buf), v).ptr);
}

std::string Show(std::string_view t) {
  std::string s;
  for (char c : t.substr(0, 32)) s += (c >= 32 && c < 127) ? c : '?';
  return t.size() > 32 ? s + "..." : s;
}

// Netpbm PGM (P2 ASCII, P5 binary; netpbm.sourceforge.net/doc/pgm.html):
// magic, width, height, maxval separated by whitespace and '#' comments,
// one whitespace byte, then the pixels (P5: 1 or 2 big-endian bytes each).
Expected<RawImage> DecodePgm(const std::string& bytes, const std::string& path) {
  const bool ascii = bytes[1] == '2';
  std::size_t pos = 2;
  const auto line_of = [&](std::size_t at) {
    return 1 + static_cast<long>(
                   std::count(bytes.begin(), bytes.begin() + static_cast<long>(std::min(at, bytes.size())), '\n'));
  };
  const auto is_space = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
  };
  const auto next_int = [&](const char* field, long long lo, long long hi, long long* out) -> Status {
    while (pos < bytes.size() && (is_space(bytes[pos]) || bytes[pos] == '#')) {
      if (bytes[pos] == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
      } else {
        ++pos;
      }
    }
    const std::size_t start = pos;
    while (pos < bytes.size() && !is_space(bytes[pos]) && bytes[pos] != '#' && pos - start < 32) ++pos;
    const std::string_view tok(bytes.data() + start, pos - start);
    const std::optional<long long> v = ParseInt(tok);
    if (!v || *v < lo || *v > hi) {
      return ParseError(path, line_of(start),
                        std::string("PGM: expected ") + field + " in [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + "], got " + (tok.empty() ? "end of file" : "'" + Show(tok) + "'"));
    }
    *out = *v;
    return Status::Ok();
  };
  long long w = 0, h = 0, maxval = 0;
  LS_RETURN_IF_ERROR(next_int("width", 1, kMaxSide, &w));
  LS_RETURN_IF_ERROR(next_int("height", 1, kMaxSide, &h));
  LS_RETURN_IF_ERROR(next_int("maxval", 1, 65535, &maxval));
  if (w * h > kMaxCells)
    return ParseError(path, line_of(pos),
                      "PGM: " + std::to_string(w) + "x" + std::to_string(h) + " is too large for a map");
  if (pos >= bytes.size() || !is_space(bytes[pos]))
    return ParseError(path, line_of(pos), "PGM: expected whitespace after maxval");
  ++pos;
  RawImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.maxval = static_cast<int>(maxval);
  const std::size_t cells = static_cast<std::size_t>(w * h);
  if (!ascii) {
    const std::size_t bytes_per = maxval > 255 ? 2 : 1;
    if (bytes.size() - pos < cells * bytes_per) {
      return ParseError(path, 0,
                        "PGM: truncated pixel data, expected " + std::to_string(cells * bytes_per) + " bytes, got " +
                            std::to_string(bytes.size() - pos));
    }
    img.data.resize(cells);
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
    for (std::size_t i = 0; i < cells; ++i) {
      img.data[i] = bytes_per == 1 ? p[i] : static_cast<std::uint16_t>((p[2 * i] << 8) | p[2 * i + 1]);
      if (img.data[i] > maxval) {
        return ParseError(path, 0,
                          "PGM: pixel " + std::to_string(i) + " is " + std::to_string(img.data[i]) + ", above maxval " +
                              std::to_string(maxval));
      }
    }
    return img;
  }
  if ((bytes.size() - pos + 1) / 2 < cells) {  // each value needs a digit and a separator
    return ParseError(
        path, line_of(pos),
        "PGM: truncated pixel data, " + std::to_string(cells) + " values cannot fit in the rest of the file");
  }
  img.data.resize(cells);
  for (std::size_t i = 0; i < cells; ++i) {
    long long v = 0;
    LS_RETURN_IF_ERROR(next_int("a pixel value", 0, maxval, &v));
    img.data[i] = static_cast<std::uint16_t>(v);
  }
  return img;
}

// PNG and whatever else OpenCV decodes (8- or 16-bit, 1 to 4 channels).
Expected<RawImage> DecodeWithOpenCv(const std::string& bytes, const std::string& path) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    return ParseError(path, 0, "image file is too large for a map");
  cv::Mat m;
  try {
    const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
    m = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return ParseError(path, 0, std::string("cannot decode image: ") + e.what());
  }
  if (m.empty()) return ParseError(path, 0, "cannot decode image (expected PGM, PNG or another format OpenCV reads)");
  if (m.depth() != CV_8U && m.depth() != CV_16U) return Unsupported(path + ": only 8- and 16-bit images can be maps");
  if (m.channels() < 1 || m.channels() > 4)
    return Unsupported(path + ": " + std::to_string(m.channels()) + " channels");
  if (static_cast<long long>(m.rows) * m.cols > kMaxCells) return ParseError(path, 0, "image is too large for a map");
  RawImage img;
  img.width = m.cols;
  img.height = m.rows;
  img.channels = m.channels();
  img.maxval = m.depth() == CV_8U ? 255 : 65535;
  img.data.resize(static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols) *
                  static_cast<std::size_t>(img.channels));
  std::size_t k = 0;
  for (int r = 0; r < m.rows; ++r) {
    for (int c = 0; c < m.cols * img.channels; ++c) {
      img.data[k++] = m.depth() == CV_8U ? m.ptr<std::uint8_t>(r)[c] : m.ptr<std::uint16_t>(r)[c];
    }
  }
  return img;
}

// map_server's pixel -> cell rule (see the header).
std::int8_t CellValue(double color_avg, double alpha, double maxval, const MapServerMetadata& md) {
  if (md.mode == "raw") {
    const double v = std::round(color_avg / maxval * 255.0);
    return v >= 0.0 && v <= 100.0 ? static_cast<std::int8_t>(v) : OccupancyGrid::kUnknown;
  }
  if (md.negate) color_avg = maxval - color_avg;
  const double occ = (maxval - color_avg) / maxval;
  if (md.mode == "scale" && alpha == 0.0) return OccupancyGrid::kUnknown;
  if (occ > md.occupied_thresh) return OccupancyGrid::kOccupied;
  if (occ < md.free_thresh) return OccupancyGrid::kFree;
  if (md.mode == "trinary") return OccupancyGrid::kUnknown;
  const double v = std::rint((occ - md.free_thresh) / (md.occupied_thresh - md.free_thresh) * 100.0);
  return static_cast<std::int8_t>(std::clamp(v, 0.0, 100.0));
}

Status ValidateMetadata(const MapServerMetadata& md, const std::string& where) {
  if (!(md.resolution_m > 0.0) || !std::isfinite(md.resolution_m))
    return InvalidArgument(where + "resolution must be > 0, got " + Num(md.resolution_m));
  if (!(md.free_thresh >= 0.0 && md.free_thresh <= 1.0))
    return InvalidArgument(where + "free_thresh must be in [0, 1], got " + Num(md.free_thresh));
  if (!(md.occupied_thresh >= 0.0 && md.occupied_thresh <= 1.0))
    return InvalidArgument(where + "occupied_thresh must be in [0, 1], got " + Num(md.occupied_thresh));
  if (!(md.free_thresh < md.occupied_thresh))
    return InvalidArgument(where + "free_thresh (" + Num(md.free_thresh) + ") must be below occupied_thresh (" +
                           Num(md.occupied_thresh) + ")");
  if (md.mode != "trinary" && md.mode != "scale" && md.mode != "raw")
    return InvalidArgument(where + "mode must be trinary, scale or raw, got '" + md.mode + "'");
  if (!std::isfinite(md.origin.x()) || !std::isfinite(md.origin.y()) || !std::isfinite(md.origin.yaw()))
    return InvalidArgument(where + "origin must be finite");
  return Status::Ok();
}

OccupancyGrid ToGrid(const RawImage& img, const MapServerMetadata& md) {
  OccupancyGrid grid(img.width, img.height, md.resolution_m, md.origin);
  const int ch = img.channels;
  const int colors = img.has_alpha() ? ch - 1 : ch;
  // ROS quirk, kept: in trinary mode the alpha channel is averaged in with
  // the colours; grey is expanded to (g, g, g) first, as SDL and
  // GraphicsMagick do, so grey+alpha averages (3 g + a) / 4.
  const bool alpha_in_mean = md.mode == "trinary" && img.has_alpha();
  const double maxval = img.maxval;
  std::vector<std::int8_t> lut;  // one-channel images: one value per grey level
  if (ch == 1) {
    lut.resize(static_cast<std::size_t>(img.maxval) + 1);
    for (int g = 0; g <= img.maxval; ++g) lut[static_cast<std::size_t>(g)] = CellValue(g, maxval, maxval, md);
  }
  for (int row = 0; row < img.height; ++row) {
    for (int col = 0; col < img.width; ++col) {
      const std::size_t at =
          (static_cast<std::size_t>(row) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(col)) *
          static_cast<std::size_t>(ch);
      std::int8_t v = 0;
      if (ch == 1) {
        v = lut[img.data[at]];
      } else {
        double color_sum = 0.0;
        for (int k = 0; k < colors; ++k) color_sum += img.data[at + static_cast<std::size_t>(k)];
        if (colors == 1) color_sum *= 3.0;
        const double alpha = img.has_alpha() ? img.data[at + static_cast<std::size_t>(ch - 1)] : maxval;
        v = CellValue(alpha_in_mean ? (color_sum + alpha) / 4.0 : color_sum / 3.0, alpha, maxval, md);
      }
      grid.Set(col, img.height - 1 - row, v);
    }
  }
  return grid;
}

Expected<RawImage> DecodeImageBytes(const std::string& bytes, const std::string& path) {
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '5')) return DecodePgm(bytes, path);
  return DecodeWithOpenCv(bytes, path);
}

Expected<RawImage> DecodeImageFile(const std::string& path) {
  LS_ASSIGN_OR_RETURN(const std::string bytes, ReadFileToString(path));
  return DecodeImageBytes(bytes, path);
}

// Where ParseYaml found what it checks after the walk.
struct MapYamlLines {
  long image = 0;
  // image_sha256: the SHA-256 of the image file as the writer wrote it
  // (map_publish.h), or empty; map_server and nav2 ignore the key.
  std::string image_sha256;
  long image_sha256_line = 0;
  long thresholds = 0;  // the later of the two threshold keys
};

Status ParseOrigin(const YAML::Node& v, const std::string& path, long line, MapServerMetadata* md) {
  if (!v.IsSequence() || v.size() != 3) return ParseError(path, line, "origin: expected [x, y, yaw]");
  double o[3] = {0, 0, 0};
  for (std::size_t i = 0; i < 3; ++i) {
    const std::optional<double> d = v[i].IsScalar() ? ParseDouble(v[i].Scalar()) : std::nullopt;
    if (!d) {
      return ParseError(path, line,
                        "origin: expected [x, y, yaw] numbers, got '" +
                            Show(v[i].IsScalar() ? v[i].Scalar() : "(not a scalar)") + "'");
    }
    o[i] = *d;
  }
  md->origin = Pose2(o[0], o[1], o[2]);
  return Status::Ok();
}

// One key of a map YAML (the seven map_server keys, no others).
Status ParseMapKey(const std::string& key, const YAML::Node& v, const std::string& path, long line,
                   MapServerMetadata* md, MapYamlLines* lines) {
  const auto fail = [&](const std::string& what) {
    return ParseError(path, line,
                      key + ": " + what + ", got '" + Show(v.IsScalar() ? v.Scalar() : "(not a scalar)") + "'");
  };
  if (key == "origin") return ParseOrigin(v, path, line, md);
  const bool known = key == "image" || key == "resolution" || key == "occupied_thresh" || key == "free_thresh" ||
                     key == "negate" || key == "mode" || key == "image_sha256";
  if (!known) {
    return ParseError(path, line,
                      "unknown key '" + Show(key) +
                          "' (a map YAML has image, resolution, origin, negate, occupied_thresh, free_thresh, mode, "
                          "image_sha256)");
  }
  if (!v.IsScalar()) return fail("expected a scalar");
  const std::string& s = v.Scalar();
  if (key == "image") {
    if (s.empty()) return fail("expected an image file name");
    md->image = s;
    lines->image = line;
  } else if (key == "image_sha256") {
    if (s.size() != 64 || s.find_first_not_of("0123456789abcdef") != std::string::npos) {
      return fail("expected 64 lowercase hex digits");
    }
    lines->image_sha256 = s;
    lines->image_sha256_line = line;
  } else if (key == "negate") {
    if (s != "0" && s != "1" && s != "true" && s != "false") return fail("expected 0 or 1");
    md->negate = s == "1" || s == "true";
  } else if (key == "mode") {
    if (s != "trinary" && s != "scale" && s != "raw") return fail("expected trinary, scale or raw");
    md->mode = s;
  } else {  // resolution, occupied_thresh, free_thresh
    const std::optional<double> d = ParseDouble(s);
    if (!d) return fail("expected a number");
    if (key == "resolution" && !(*d > 0.0)) return fail("expected a resolution > 0 (m/pixel)");
    if (key != "resolution" && !(*d >= 0.0 && *d <= 1.0)) return fail("expected a threshold in [0, 1]");
    (key == "resolution" ? md->resolution_m : key == "free_thresh" ? md->free_thresh : md->occupied_thresh) = *d;
    if (key != "resolution") lines->thresholds = std::max(lines->thresholds, line);
  }
  return Status::Ok();
}

// Strict map YAML: the seven map_server keys, no others, no duplicates.
Expected<MapServerMetadata> ParseYaml(const std::string& text, const std::string& path, MapYamlLines* lines_out) {
  MapServerMetadata md;
  MapYamlLines lines;
  try {
    const YAML::Node doc = YAML::Load(text);
    if (doc.IsNull()) return ParseError(path, 0, "empty map YAML, expected image, resolution and origin");
    if (!doc.IsMap()) {
      return ParseError(path, YamlLine(doc), "expected a YAML mapping with image, resolution and origin");
    }
    std::set<std::string> seen;
    const auto key_fn = [&](const YAML::Node& k, const std::string& key, const YAML::Node& v) {
      seen.insert(key);
      return ParseMapKey(key, v, path, YamlLine(k), &md, &lines);
    };
    LS_RETURN_IF_ERROR(ForEachYamlKey(doc, path, "", key_fn));
    for (const char* required : {"image", "resolution", "origin"}) {
      if (seen.count(required) == 0) return ParseError(path, 0, std::string("missing required key '") + required + "'");
    }
    if (!(md.free_thresh < md.occupied_thresh)) {
      return ParseError(
          path, lines.thresholds,
          "free_thresh (" + Num(md.free_thresh) + ") must be below occupied_thresh (" + Num(md.occupied_thresh) + ")");
    }
  } catch (const YAML::Exception& e) {
    return ParseError(path, e.mark.line + 1, "invalid YAML: " + e.msg);
  } catch (const std::exception& e) {
    return ParseError(path, 0, std::string("invalid YAML: ") + e.what());
  }
  const Status st = ValidateMetadata(md, "");
  if (!st.ok()) return ParseError(path, 0, st.message());
  *lines_out = lines;
  return md;
}

// The image the map YAML at `path` names now; "" when there is none.
std::string CurrentImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return "";
  auto text = ReadFileToString(path);
  if (!text.ok() || text->size() > kMaxYamlBytes) return "";
  MapYamlLines lines;
  auto md = ParseYaml(*text, path, &lines);
  return md.ok() ? md->image : "";
}

}  // namespace

Expected<OccupancyGrid> ReadMapServerMap(const std::string& yaml_path, MapServerMetadata* metadata_out) {
  LS_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(yaml_path, kMaxYamlBytes));
  MapYamlLines lines;
  LS_ASSIGN_OR_RETURN(const MapServerMetadata md, ParseYaml(text, yaml_path, &lines));
  const std::filesystem::path image(md.image);
  const std::string image_path =
      image.is_absolute() ? image.string() : (std::filesystem::path(yaml_path).parent_path() / image).string();
  Expected<std::string> bytes = ReadFileToString(image_path);
  Expected<RawImage> img = bytes.ok() ? DecodeImageBytes(*bytes, image_path) : Expected<RawImage>(bytes.status());
  if (!img.ok()) {
    return Status(img.status().code(), yaml_path + ":" + std::to_string(lines.image) + ": image '" + Show(md.image) +
                                           "': " + img.status().message());
  }
  if (!lines.image_sha256.empty() && Sha256Hex(*bytes) != lines.image_sha256) {
    return ParseError(yaml_path, lines.image_sha256_line,
                      "image '" + Show(md.image) +
                          "' is not the file this YAML was written with (its SHA-256 differs): a torn map, the YAML "
                          "of one write beside the image of another (an interrupted write, or a file replaced by "
                          "hand); rebuild the map or restore the pair");
  }
  if (metadata_out != nullptr) *metadata_out = md;
  return ToGrid(*img, md);
}

Expected<OccupancyGrid> ReadMapImage(const std::string& image_path, const MapServerMetadata& metadata) {
  LS_RETURN_IF_ERROR(ValidateMetadata(metadata, "map metadata for " + image_path + ": "));
  LS_ASSIGN_OR_RETURN(const RawImage img, DecodeImageFile(image_path));
  return ToGrid(img, metadata);
}

Status WriteMapServerMap(const std::string& yaml_path, const OccupancyGrid& grid, const MapServerMetadata& metadata) {
  if (grid.empty()) return InvalidArgument(yaml_path + ": cannot write an empty grid");
  MapServerMetadata md = metadata;  // the grid's own resolution and origin win
  md.resolution_m = grid.resolution();
  md.origin = grid.origin();
  LS_RETURN_IF_ERROR(ValidateMetadata(md, yaml_path + ": "));
  const auto classify = [&](int grey) { return CellValue(grey, 255.0, 255.0, md); };
  const auto grey_for = [&](double p) {  // the grey whose p (before thresholds) is `p`
    const double g = std::round(255.0 * (md.negate ? p : 1.0 - p));
    return static_cast<int>(std::clamp(g, 0.0, 255.0));
  };
  const auto flip = [&](int g) { return md.negate ? 255 - g : g; };
  // map_saver's greys (occupied 0, free 254, unknown 205), unless these
  // thresholds would read them back as something else.
  const auto pick = [&](std::initializer_list<int> candidates, std::int8_t want) {
    for (int g : candidates) {
      if (classify(g) == want) return g;
    }
    return -1;
  };
  const int occupied = pick({flip(0)}, OccupancyGrid::kOccupied);
  const int free = pick({flip(254), flip(255)}, OccupancyGrid::kFree);
  const int unknown = md.mode == "trinary" ? pick({flip(205), grey_for(0.5 * (md.free_thresh + md.occupied_thresh))},
                                                  OccupancyGrid::kUnknown)
                                           : flip(205);  // scale: no grey means unknown without alpha
  if (md.mode != "raw" && (occupied < 0 || free < 0 || unknown < 0)) {
    return InvalidArgument(yaml_path + ": thresholds free " + Num(md.free_thresh) + ", occupied " +
                           Num(md.occupied_thresh) + " leave no grey level for one of free, occupied, unknown");
  }
  std::uint8_t lut[256];  // cell value + 1 -> grey; index 0 and > 101 unknown
  for (int v = -1; v <= 100; ++v) {
    int g = unknown;
    if (md.mode == "raw") {
      g = v < 0 ? 255 : v;
    } else if (md.mode == "scale") {
      g = v < 0      ? unknown
          : v == 0   ? free
          : v == 100 ? occupied
                     : grey_for(md.free_thresh + v / 100.0 * (md.occupied_thresh - md.free_thresh));
    } else if (v >= 0 && v <= std::rint(md.free_thresh * 100.0)) {
      g = free;
    } else if (v >= std::rint(md.occupied_thresh * 100.0)) {
      g = occupied;
    }
    lut[v + 1] = static_cast<std::uint8_t>(g);
  }
  std::string pgm = "P5\n# CREATOR: locstudio map_server.cpp " + Num(md.resolution_m) + " m/pix\n" +
                    std::to_string(grid.width()) + " " + std::to_string(grid.height()) + "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + grid.cells().size());
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      const int v = grid.At(ix, iy);
      const std::size_t row = static_cast<std::size_t>(grid.height() - 1 - iy);
      pgm[header + row * static_cast<std::size_t>(grid.width()) + static_cast<std::size_t>(ix)] =
          static_cast<char>(lut[v < -1 || v > 100 ? 0 : v + 1]);
    }
  }
  // map_saver's layout, through the YAML writer: an image name such as
  // "floor #2.pgm" or "a: b.pgm" is quoted.
  const auto yaml_text = [&](const std::string& image, const std::string& sha) {
    YAML::Emitter out;
    ConfigureYamlEmitter(out);
    out << YAML::BeginMap << YAML::Key << "image" << YAML::Value << image;
    out << YAML::Key << "mode" << YAML::Value << md.mode;
    out << YAML::Key << "resolution" << YAML::Value << Num(md.resolution_m);
    out << YAML::Key << "origin" << YAML::Value << YAML::Flow << YAML::BeginSeq << Num(md.origin.x())
        << Num(md.origin.y()) << Num(md.origin.yaw()) << YAML::EndSeq;
    out << YAML::Key << "negate" << YAML::Value << (md.negate ? "1" : "0");
    out << YAML::Key << "occupied_thresh" << YAML::Value << Num(md.occupied_thresh);
    out << YAML::Key << "free_thresh" << YAML::Value << Num(md.free_thresh);
    out << YAML::Key << "image_sha256" << YAML::Value << sha << YAML::EndMap;
    return YamlText(out);
  };
  return map_internal::PublishMapPair(yaml_path, pgm, CurrentImage(yaml_path), yaml_text);
}

}  // namespace locstudio
