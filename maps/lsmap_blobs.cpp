#include "maps/lsmap_blobs.h"

#include <cstring>

namespace locstudio::lsmap {

// Hosts are little-endian (static_assert in lsmap_sqlite.cpp), so values are
// copied as they lie in memory.

namespace {

template <typename T>
void Put(std::string* out, const T& v) {
  out->append(reinterpret_cast<const char*>(&v), sizeof v);
}

template <typename T>
T Get(const char*& p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  p += sizeof v;
  return v;
}

Status CheckSize(std::string_view blob, std::size_t expected, const char* name) {
  if (blob.size() == expected) return Status::Ok();
  return InvalidArgument(std::string(name) + " blob is " + std::to_string(blob.size()) + " bytes, expected " +
                         std::to_string(expected));
}

}  // namespace

std::string PackFloats(const std::vector<float>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
}

std::string PackDoubles(const std::vector<double>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
}

std::string PackKeypoints(const std::vector<OrbKeypoint>& v) {
  std::string out;
  out.reserve(v.size() * kKeypointBytes);
  for (const OrbKeypoint& k : v) {
    Put(&out, k.x_px);
    Put(&out, k.y_px);
    Put(&out, k.size_px);
    Put(&out, k.angle_deg);
    Put(&out, k.response);
    Put(&out, k.octave);
  }
  return out;
}

std::string PackDescriptors(const std::vector<OrbDescriptor>& v) {
  std::string out;
  out.reserve(v.size() * kOrbDescriptorBytes);
  for (const OrbDescriptor& d : v) out.append(reinterpret_cast<const char*>(d.data()), d.size());
  return out;
}

std::string PackPoints(const std::vector<std::optional<Eigen::Vector3d>>& v) {
  std::string out;
  out.reserve(v.size() * kPointBytes);
  for (const auto& p : v) {
    const Eigen::Vector3d xyz = p.value_or(Eigen::Vector3d::Zero());
    Put(&out, static_cast<std::uint8_t>(p.has_value() ? 1 : 0));
    for (int i = 0; i < 3; ++i) Put(&out, xyz[i]);
  }
  return out;
}

std::string PackPolygon(const std::vector<Eigen::Vector2d>& v) {
  std::string out;
  out.reserve(v.size() * 16);
  for (const Eigen::Vector2d& p : v) {
    Put(&out, p.x());
    Put(&out, p.y());
  }
  return out;
}

Status UnpackFloats(std::string_view blob, std::size_t count, const char* name, std::vector<float>* out) {
  LS_RETURN_IF_ERROR(CheckSize(blob, count * sizeof(float), name));
  out->resize(count);
  if (count > 0) std::memcpy(out->data(), blob.data(), blob.size());
  return Status::Ok();
}

Status UnpackDoubles(std::string_view blob, const char* name, std::vector<double>* out) {
  if (blob.size() % sizeof(double) != 0) {
    return InvalidArgument(std::string(name) + " blob is " + std::to_string(blob.size()) +
                           " bytes, expected a multiple of 8");
  }
  out->resize(blob.size() / sizeof(double));
  if (!out->empty()) std::memcpy(out->data(), blob.data(), blob.size());
  return Status::Ok();
}

Status UnpackKeypoints(std::string_view blob, std::size_t count, std::vector<OrbKeypoint>* out) {
  LS_RETURN_IF_ERROR(CheckSize(blob, count * kKeypointBytes, "keypoints"));
  out->resize(count);
  const char* p = blob.data();
  for (OrbKeypoint& k : *out) {
    k.x_px = Get<float>(p);
    k.y_px = Get<float>(p);
    k.size_px = Get<float>(p);
    k.angle_deg = Get<float>(p);
    k.response = Get<float>(p);
    k.octave = Get<std::int32_t>(p);
  }
  return Status::Ok();
}

Status UnpackDescriptors(std::string_view blob, std::size_t count, std::vector<OrbDescriptor>* out) {
  LS_RETURN_IF_ERROR(CheckSize(blob, count * kOrbDescriptorBytes, "descriptors"));
  out->resize(count);
  for (std::size_t i = 0; i < count; ++i) std::memcpy((*out)[i].data(), blob.data() + i * kOrbDescriptorBytes, 32);
  return Status::Ok();
}

Status UnpackPoints(std::string_view blob, std::size_t count, std::vector<std::optional<Eigen::Vector3d>>* out) {
  LS_RETURN_IF_ERROR(CheckSize(blob, count * kPointBytes, "points"));
  out->assign(count, std::nullopt);
  const char* p = blob.data();
  for (std::size_t i = 0; i < count; ++i) {
    const auto has = Get<std::uint8_t>(p);
    Eigen::Vector3d xyz;
    for (int k = 0; k < 3; ++k) xyz[k] = Get<double>(p);
    if (has > 1) {
      return InvalidArgument("points blob: point " + std::to_string(i) + " has flag " + std::to_string(has) +
                             ", expected 0 or 1");
    }
    if (has == 1) (*out)[i] = xyz;
  }
  return Status::Ok();
}

Status UnpackPolygon(std::string_view blob, std::vector<Eigen::Vector2d>* out) {
  std::vector<double> xy;
  LS_RETURN_IF_ERROR(UnpackDoubles(blob, "polygon", &xy));
  if (xy.size() % 2 != 0) {
    return InvalidArgument("polygon blob is " + std::to_string(blob.size()) + " bytes, expected a multiple of 16");
  }
  out->clear();
  for (std::size_t i = 0; i + 1 < xy.size(); i += 2) out->emplace_back(xy[i], xy[i + 1]);
  return Status::Ok();
}

}  // namespace locstudio::lsmap
