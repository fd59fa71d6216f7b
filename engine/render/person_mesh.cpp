#include "engine/render/person_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace locstudio {

namespace {

constexpr int kSides = 16;
constexpr double kTwoPi = 6.283185307179586;

// One elliptic ring of a tube: height, centre and half-axes (x forward, y left).
struct Ring {
  double z, cx, cy, rx, ry;
};

struct P3 {
  double x, y, z;
};

P3 Sub(const P3& a, const P3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
P3 Cross(const P3& a, const P3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
P3 Unit(const P3& a) {
  const double n = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  return n > 0.0 ? P3{a.x / n, a.y / n, a.z / n} : P3{0.0, 0.0, 1.0};
}

PersonVertex Vertex(const P3& p, const P3& n, BodyPart part) {
  return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), static_cast<float>(part),
          static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)};
}

// A closed tube through `rings` (bottom to top) with flat caps at both ends;
// normals from the surface's two tangents.
void Tube(const std::vector<Ring>& rings, BodyPart part, std::vector<PersonVertex>* out) {
  const int n = static_cast<int>(rings.size());
  auto at = [&](int i, int j) {
    const Ring& r = rings[static_cast<std::size_t>(std::clamp(i, 0, n - 1))];
    const double t = kTwoPi * j / kSides;
    return P3{r.cx + r.rx * std::cos(t), r.cy + r.ry * std::sin(t), r.z};
  };
  auto normal = [&](int i, int j) {
    const P3 along = Sub(at(i, j + 1), at(i, j - 1));
    const P3 up = Sub(at(i + 1, j), at(i - 1, j));
    return Unit(Cross(along, up));
  };
  auto put = [&](int i, int j) { out->push_back(Vertex(at(i, j), normal(i, j), part)); };
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = 0; j < kSides; ++j) {
      put(i, j), put(i, j + 1), put(i + 1, j + 1);
      put(i, j), put(i + 1, j + 1), put(i + 1, j);
    }
  }
  for (const int i : {0, n - 1}) {
    const Ring& r = rings[static_cast<std::size_t>(i)];
    const P3 centre{r.cx, r.cy, r.z}, cap_normal{0.0, 0.0, i == 0 ? -1.0 : 1.0};
    for (int j = 0; j < kSides; ++j) {
      const int a = i == 0 ? j + 1 : j, b = i == 0 ? j : j + 1;  // outward winding
      out->push_back(Vertex(centre, cap_normal, part));
      out->push_back(Vertex(at(i, a), cap_normal, part));
      out->push_back(Vertex(at(i, b), cap_normal, part));
    }
  }
}

// An ellipsoid as a tube of rings at latitudes -80..80 degrees.
std::vector<Ring> Ellipsoid(double cx, double cz, double rx, double ry, double rz) {
  std::vector<Ring> rings;
  for (int k = -8; k <= 8; ++k) {
    const double lat = k * 10.0 * kTwoPi / 360.0;
    rings.push_back({cz + rz * std::sin(lat), cx, 0.0, rx * std::cos(lat), ry * std::cos(lat)});
  }
  return rings;
}

// The rings of an arm (side = +1 left, -1 right), shoulder to fingertips.
std::vector<Ring> Arm(double side) {
  return {{0.76, 0.025, side * 0.2, 0.03, 0.02},   {0.79, 0.025, side * 0.2, 0.036, 0.024},
          {0.86, 0.02, side * 0.201, 0.036, 0.03}, {0.92, 0.015, side * 0.201, 0.037, 0.034},
          {1.12, 0.005, side * 0.2, 0.042, 0.04},  {1.30, 0.0, side * 0.198, 0.048, 0.045},
          {1.40, 0.0, side * 0.192, 0.052, 0.05},  {1.44, 0.0, side * 0.18, 0.04, 0.04}};
}

// The rings of a leg, sole to hip.
std::vector<Ring> Leg(double side) {
  return {{0.0, 0.035, side * 0.09, 0.095, 0.048}, {0.09, 0.03, side * 0.09, 0.09, 0.046},
          {0.12, 0.0, side * 0.09, 0.046, 0.043},  {0.45, 0.005, side * 0.09, 0.055, 0.05},
          {0.55, 0.0, side * 0.09, 0.062, 0.058},  {0.80, 0.0, side * 0.088, 0.082, 0.076},
          {0.92, 0.0, side * 0.08, 0.085, 0.08}};
}

// splitmix-style integer hash stream of the id (fixed: the same look in
// every run and on every machine).
class LookStream {
 public:
  explicit LookStream(int id) : h_(static_cast<std::uint32_t>(id) * 2654435761u + 0x6a09e667u) {}
  float Next() {
    h_ ^= h_ >> 15;
    h_ *= 2246822519u;
    h_ ^= h_ >> 13;
    h_ *= 3266489917u;
    h_ ^= h_ >> 16;
    return static_cast<float>(h_ % 1000u) / 1000.0f;
  }
  int Pick(int n) { return std::min(n - 1, static_cast<int>(Next() * static_cast<float>(n))); }

 private:
  std::uint32_t h_;
};

void Hsv(float h, float s, float v, float* rgb) {
  const float k[3] = {5.0f, 3.0f, 1.0f};
  for (int c = 0; c < 3; ++c) {
    const float t = std::fmod(k[c] + h * 6.0f, 6.0f);
    rgb[c] = v - v * s * std::max(0.0f, std::min({t, 4.0f - t, 1.0f}));
  }
}

}  // namespace

std::vector<PersonVertex> BuildPersonMesh() {
  std::vector<PersonVertex> v;
  Tube(Ellipsoid(0.01, 1.59, 0.1, 0.085, 0.11), BodyPart::kHead, &v);
  Tube({{1.42, 0.0, 0.0, 0.05, 0.05}, {1.53, 0.005, 0.0, 0.048, 0.048}}, BodyPart::kNeck, &v);
  Tube({{0.82, 0.0, 0.0, 0.11, 0.165},
        {0.95, 0.0, 0.0, 0.1, 0.155},
        {1.10, 0.005, 0.0, 0.105, 0.16},
        {1.28, 0.01, 0.0, 0.115, 0.17},
        {1.40, 0.0, 0.0, 0.105, 0.175},
        {1.45, 0.0, 0.0, 0.08, 0.125},
        {1.48, 0.0, 0.0, 0.05, 0.06}},
       BodyPart::kTorso, &v);
  Tube(Arm(1.0), BodyPart::kLeftArm, &v);
  Tube(Arm(-1.0), BodyPart::kRightArm, &v);
  Tube(Leg(1.0), BodyPart::kLeftLeg, &v);
  Tube(Leg(-1.0), BodyPart::kRightLeg, &v);
  return v;
}

std::array<float, 16> PersonLook(int id) {
  static constexpr float kSkin[5][3] = {
      {0.93f, 0.76f, 0.64f}, {0.85f, 0.64f, 0.5f}, {0.72f, 0.52f, 0.38f}, {0.55f, 0.38f, 0.26f}, {0.38f, 0.26f, 0.18f}};
  static constexpr float kHair[6][3] = {{0.08f, 0.06f, 0.05f}, {0.25f, 0.16f, 0.09f}, {0.55f, 0.42f, 0.25f},
                                        {0.8f, 0.7f, 0.45f},   {0.5f, 0.5f, 0.5f},    {0.45f, 0.2f, 0.1f}};
  static constexpr float kTrousers[6][3] = {{0.2f, 0.28f, 0.45f}, {0.12f, 0.15f, 0.25f}, {0.07f, 0.07f, 0.08f},
                                            {0.6f, 0.52f, 0.38f}, {0.35f, 0.35f, 0.37f}, {0.3f, 0.22f, 0.15f}};
  LookStream s(id);
  std::array<float, 16> look{};
  const float value = 0.2f + 0.7f * s.Next();
  Hsv(s.Next(), 0.25f + 0.65f * s.Next(), value, &look[0]);
  // The second colour contrasts in brightness with the first.
  Hsv(s.Next(), 0.2f + 0.5f * s.Next(), value > 0.5f ? 0.12f + 0.2f * s.Next() : 0.7f + 0.25f * s.Next(), &look[3]);
  const int trousers = s.Pick(6), skin = s.Pick(5), hair = s.Pick(6);
  std::copy(kTrousers[trousers], kTrousers[trousers] + 3, &look[6]);
  std::copy(kSkin[skin], kSkin[skin] + 3, &look[9]);
  std::copy(kHair[hair], kHair[hair] + 3, &look[12]);
  // Solid half the time, else stripes, checks or an open jacket.
  const int pattern = s.Pick(8);
  look[15] = static_cast<float>(pattern < 4 ? 0 : pattern < 6 ? 1 : pattern - 4);
  return look;
}

}  // namespace locstudio
