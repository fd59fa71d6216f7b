#include "maps/octomap_voxels.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>

namespace locstudio {
namespace {

constexpr std::string_view kHeader = "# Octomap OcTree binary file";
constexpr int kTreeDepth = 16;
constexpr std::size_t kMaxHeaderLines = 64;

struct Header {
  std::string id;
  std::optional<std::size_t> size;
  std::optional<double> res;
  std::size_t data_offset = 0;
};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

Status HeaderError(std::string_view what, std::size_t line, const std::string& message) {
  return DataError(std::string(what) + ": .bt header line " + std::to_string(line) + ": " + message);
}

Status ParseHeaderField(std::string_view key, std::string_view value, std::string_view what, std::size_t line_no,
                        Header* h) {
  if (key == "id") {
    h->id = std::string(value);
  } else if (key == "size") {
    std::size_t n = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
    if (ec != std::errc() || end != value.data() + value.size()) {
      return HeaderError(what, line_no, "size '" + std::string(value) + "' is not a node count");
    }
    h->size = n;
  } else if (key == "res") {
    // std::from_chars for double is in GCC 11+; strtod needs a terminated string.
    const std::string text(value);
    char* end = nullptr;
    const double r = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(r) || r <= 0.0 || r > 1.0e3) {
      return HeaderError(what, line_no, "res '" + text + "' is not a leaf size in metres in (0, 1000]");
    }
    h->res = r;
  }
  // Other keys: OctoMap skips them too.
  return Status::Ok();
}

Expected<Header> ParseHeader(std::string_view bytes, std::string_view what) {
  Header h;
  std::size_t pos = 0;
  if (bytes.substr(0, kHeader.size()) != kHeader) {
    return DataError(std::string(what) + ": not an OctoMap binary tree (.bt): the first line is not '" +
                     std::string(kHeader) + "'");
  }
  for (std::size_t line_no = 1; line_no <= kMaxHeaderLines; ++line_no) {
    const std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) {
      return DataError(std::string(what) + ": .bt header ends without a 'data' line (line " + std::to_string(line_no) +
                       ")");
    }
    const std::string_view line = Trim(bytes.substr(pos, eol - pos));
    pos = eol + 1;
    if (line_no == 1) continue;  // the header line, checked above
    if (line.empty() || line.front() == '#') continue;
    const std::size_t space = line.find_first_of(" \t");
    const std::string_view key = line.substr(0, space);
    const std::string_view value = space == std::string_view::npos ? std::string_view() : Trim(line.substr(space));
    if (key == "data") {
      h.data_offset = pos;
      if (h.id != "OcTree") {
        return HeaderError(
            what, line_no,
            h.id.empty() ? "no 'id' line before 'data'" : "tree type '" + h.id + "' is not supported (only OcTree)");
      }
      if (!h.size) return HeaderError(what, line_no, "no 'size' line before 'data'");
      if (!h.res) return HeaderError(what, line_no, "no 'res' line before 'data'");
      return h;
    }
    LS_RETURN_IF_ERROR(ParseHeaderField(key, value, what, line_no, &h));
  }
  return DataError(std::string(what) + ": .bt header has no 'data' line in its first " +
                   std::to_string(kMaxHeaderLines) + " lines");
}

// Walks the tree depth first, checking every byte read and the depth.
class TreeReader {
 public:
  TreeReader(std::string_view data, double res, std::string_view what, OctomapVoxels* out)
      : data_(data), res_(res), what_(what), out_(out) {}

  Status ReadNode(const Eigen::Vector3d& lower, int depth) {
    if (pos_ + 2 > data_.size()) {
      return DataError(std::string(what_) + ": .bt data ends early (at byte " + std::to_string(pos_) + " of " +
                       std::to_string(data_.size()) + ", a node's child bits expected)");
    }
    const auto lo = static_cast<std::uint8_t>(data_[pos_]);
    const auto hi = static_cast<std::uint8_t>(data_[pos_ + 1]);
    pos_ += 2;
    const unsigned bits = static_cast<unsigned>(lo) | (static_cast<unsigned>(hi) << 8);
    const double child_size = res_ * std::ldexp(1.0, kTreeDepth - depth - 1);
    int inner[8];
    int inner_count = 0;
    for (int i = 0; i < 8; ++i) {
      const unsigned code = (bits >> (2 * i)) & 3u;
      if (code == 0u) continue;
      ++out_->nodes;
      const Eigen::Vector3d child_lower =
          lower + child_size * Eigen::Vector3d((i & 1) ? 1.0 : 0.0, (i & 2) ? 1.0 : 0.0, (i & 4) ? 1.0 : 0.0);
      if (code == 2u) {
        out_->occupied.push_back({child_lower + Eigen::Vector3d::Constant(0.5 * child_size), child_size});
      } else if (code == 1u) {
        ++out_->free_leaves;
      } else {
        inner[inner_count++] = i;
      }
    }
    if (inner_count > 0 && depth + 1 >= kTreeDepth) {
      return DataError(std::string(what_) + ": .bt data is garbled: an inner node at the leaf level (depth " +
                       std::to_string(kTreeDepth) + ", byte " + std::to_string(pos_ - 2) + ")");
    }
    for (int k = 0; k < inner_count; ++k) {
      const int i = inner[k];
      const Eigen::Vector3d child_lower =
          lower + child_size * Eigen::Vector3d((i & 1) ? 1.0 : 0.0, (i & 2) ? 1.0 : 0.0, (i & 4) ? 1.0 : 0.0);
      LS_RETURN_IF_ERROR(ReadNode(child_lower, depth + 1));
    }
    return Status::Ok();
  }

  std::size_t pos() const { return pos_; }

 private:
  std::string_view data_;
  double res_;
  std::string_view what_;
  OctomapVoxels* out_;
  std::size_t pos_ = 0;
};

}  // namespace

Expected<OctomapVoxels> ReadOctomapVoxels(std::string_view bt_bytes, std::string_view what) {
  LS_ASSIGN_OR_RETURN(const Header h, ParseHeader(bt_bytes, what));
  OctomapVoxels out;
  out.resolution_m = *h.res;
  const std::string_view data = bt_bytes.substr(h.data_offset);
  if (*h.size == 0) {
    if (!data.empty()) {
      return DataError(std::string(what) + ": .bt header says 0 nodes but " + std::to_string(data.size()) +
                       " bytes of tree data follow");
    }
    return out;
  }
  // A node takes at least two bits, the root two bytes: a size the data cannot hold is garbled.
  if (*h.size > 4 * data.size() + 1) {
    return DataError(std::string(what) + ": .bt header says " + std::to_string(*h.size) + " nodes, but only " +
                     std::to_string(data.size()) + " bytes of tree data follow");
  }
  out.nodes = 1;  // the root
  const Eigen::Vector3d root_lower = Eigen::Vector3d::Constant(-out.resolution_m * std::ldexp(1.0, kTreeDepth - 1));
  TreeReader reader(data, out.resolution_m, what, &out);
  LS_RETURN_IF_ERROR(reader.ReadNode(root_lower, 0));
  if (reader.pos() != data.size()) {
    return DataError(std::string(what) + ": .bt data has " + std::to_string(data.size() - reader.pos()) +
                     " bytes after the tree's last node");
  }
  if (out.nodes != *h.size) {
    return DataError(std::string(what) + ": .bt header says " + std::to_string(*h.size) + " nodes, the tree has " +
                     std::to_string(out.nodes));
  }
  return out;
}

std::vector<std::size_t> VoxelSizeHistogram(const OctomapVoxels& voxels) {
  std::vector<std::size_t> counts;
  if (voxels.resolution_m <= 0.0) return counts;
  for (const OctomapVoxel& v : voxels.occupied) {
    const int k = std::max(0, static_cast<int>(std::lround(std::log2(v.size_m / voxels.resolution_m))));
    if (static_cast<std::size_t>(k) >= counts.size()) counts.resize(k + 1, 0);
    ++counts[k];
  }
  return counts;
}

}  // namespace locstudio
