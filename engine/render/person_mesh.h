#pragma once
// The simulated camera's people: a body of head, neck, torso, two arms and
// two legs (tubes of elliptic rings and an ellipsoid head), drawn instanced
// with a walking swing, so that a HOG people detector (engine/vision/
// people_detector.h) sees the head-and-shoulders outline and the legs it
// was trained on, not a patterned post.
//
// The mesh is built once for a reference person (kReferenceHeightM tall,
// kReferenceRadiusM footprint radius: the arms' outer side) in the body
// frame (x forward, the way the person faces and walks; y to the left; z up
// from the floor). The vertex shader (resources/shaders/camera_person.vert)
// scales it to the CameraPerson's height and radius, swings the limbs about
// the hips and shoulders by walk_phase (legs +-kLegSwingRad, arms opposite
// at kArmSwingRad, a sine of the phase), turns it to the heading and puts it
// at the position. The fragment shader colours each part (hair and skin,
// shirt with a pattern, trousers, shoes) from the person's look and darkens
// the silhouette's rim (surfaces seen edge-on), the outline a person has
// against a lit wall.
//
// Looks come from the person's id through a fixed integer hash (not the
// simulator's Rng): the same id looks the same in every run.

#include <array>
#include <vector>

namespace locstudio {

constexpr double kReferenceHeightM = 1.7;
constexpr double kReferenceRadiusM = 0.25;
constexpr double kLegSwingRad = 0.3;
constexpr double kArmSwingRad = 0.25;

enum class BodyPart : int {
  kHead = 0,
  kNeck = 1,
  kTorso = 2,
  kLeftArm = 3,
  kRightArm = 4,
  kLeftLeg = 5,
  kRightLeg = 6
};

// One vertex: body-frame position of the reference person, the part, and the
// outward normal.
struct PersonVertex {
  float x = 0, y = 0, z = 0, part = 0;
  float nx = 0, ny = 0, nz = 0;
};
static_assert(sizeof(PersonVertex) == 7 * sizeof(float));

// Triangles of the reference person (counter-clockwise seen from outside).
std::vector<PersonVertex> BuildPersonMesh();

// Per-person look: 16 floats, in the order of the instance attributes after
// the body (position, radius, height) and motion (heading, phase):
// shirt (rgb), shirt second colour (rgb), trousers (rgb), skin (rgb),
// hair (rgb), pattern (0 solid, 1 stripes, 2 checks, 3 open jacket).
std::array<float, 16> PersonLook(int id);

}  // namespace locstudio
