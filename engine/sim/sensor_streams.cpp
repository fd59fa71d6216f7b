#include "engine/sim/sensor_streams.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/rng.h"

namespace locstudio::sim_internal {

namespace {

constexpr Timestamp kNone = std::numeric_limits<Timestamp>::max();

// One gait cycle (two steps) per 1.4 m walked (our choice: a 0.7 m step).
constexpr double kGaitCycleM = 1.4;

// Metres each person has walked up to each of their track's samples.
std::vector<std::vector<double>> WalkedDistances(const std::vector<PersonTrack>& tracks) {
  std::vector<std::vector<double>> walked(tracks.size());
  for (std::size_t p = 0; p < tracks.size(); ++p) {
    const auto& x = tracks[p].positions;
    walked[p].resize(x.size(), 0.0);
    for (std::size_t k = 1; k < x.size(); ++k) walked[p][k] = walked[p][k - 1] + (x[k] - x[k - 1]).norm();
  }
  return walked;
}

// The people at t: where they are, the way they walk (kept while they
// stand), and the gait phase of the distance walked.
std::vector<CameraPerson> PeopleAt(const std::vector<PersonTrack>& tracks,
                                   const std::vector<std::vector<double>>& walked, double t, double height_m) {
  std::vector<CameraPerson> people(tracks.size());
  for (std::size_t p = 0; p < tracks.size(); ++p) {
    const PersonTrack& track = tracks[p];
    CameraPerson& person = people[p];
    person = {track.PositionAt(t), track.radius_m, height_m, track.id};
    if (track.positions.size() < 2) continue;
    const double u = std::clamp(t / track.step_s, 0.0, static_cast<double>(track.positions.size() - 1));
    const std::size_t k = std::min(static_cast<std::size_t>(u), track.positions.size() - 2);
    const double f = u - static_cast<double>(k);
    person.walk_phase_rad = 6.283185307179586 * (walked[p][k] + f * (walked[p][k + 1] - walked[p][k])) / kGaitCycleM;
    const std::size_t oldest = k + 1 > 200 ? k + 1 - 200 : 0;  // look back 200 samples at most
    for (std::size_t j = k + 1; j > oldest; --j) {             // the last segment with motion, at or before t
      const Eigen::Vector2d d = track.positions[j] - track.positions[j - 1];
      if (d.squaredNorm() > 1e-12) {
        person.heading_rad = std::atan2(d.y(), d.x());
        break;
      }
    }
  }
  return people;
}

}  // namespace

namespace {

// A covered lens: black colour (a little light leaks: level 4 of 255) and
// no valid depth, the frames' sizes and types kept.
void Blacken(RgbdFrame* frame) {
  auto rgb = frame->Rgb();
  auto depth = frame->Depth();
  if (rgb.ok()) {
    Image black = **rgb;
    std::fill(black.data.begin(), black.data.end(), std::uint8_t{4});
    frame->SetRgb(std::move(black));
  }
  if (depth.ok()) {
    Image none = **depth;
    std::fill(none.data.begin(), none.data.end(), std::uint8_t{0});
    frame->SetDepth(std::move(none));
  }
}

}  // namespace

bool SensorStreams::Covered(Timestamp stamp) const {
  const double t = StampToSeconds(stamp);
  for (const CameraCoverSpec& c : scenario_.camera_covers) {
    if (t >= c.t_s && t < c.t_s + c.duration_s) return true;
  }
  return false;
}

ComponentSeeds ForkSeeds(int seed) {
  Rng master(static_cast<std::uint64_t>(seed));
  ComponentSeeds seeds;
  seeds.lidar = master.Fork();
  seeds.odometry = master.Fork();
  seeds.imu = master.Fork();
  seeds.people = master.Fork();
  seeds.camera = master.Fork();
  return seeds;
}

CameraSeeds ForkCameraSeeds(std::uint64_t camera_seed) {
  Rng rng(camera_seed);
  CameraSeeds seeds;
  seeds.noise = rng.Fork();
  seeds.texture = rng.Fork();
  return seeds;
}

// ---- the camera ----

CameraStream::CameraStream(const Scenario& scenario, const World& world, const RobotMotion& motion,
                           const std::vector<PersonTrack>& people)
    : scenario_(scenario),
      world_(world),
      motion_(motion),
      people_(people),
      walked_m_(WalkedDistances(people)),
      stamps_(SampleStamps(scenario.camera.rate_hz, scenario.settings.duration_s)) {}

CameraStream::~CameraStream() {
  if (pending_.valid()) pending_.wait();
}

Expected<std::unique_ptr<CameraStream>> CameraStream::Create(const Scenario& scenario, const World& world,
                                                             const RobotMotion& motion,
                                                             const std::vector<PersonTrack>& people, std::uint64_t seed,
                                                             const GlGetProcFn* gl) {
  std::unique_ptr<CameraStream> stream(new CameraStream(scenario, world, motion, people));
  GlGetProcFn get_proc;
  if (gl != nullptr) {
    get_proc = *gl;
  } else {
    auto ctx = OffscreenContext::Create(1, 1);
    if (!ctx.ok()) {
      return Status(ctx.status().code(), "camera: the RGB-D camera needs OpenGL and none is available (" +
                                             ctx.status().message() + "); set camera.enabled=false");
    }
    stream->own_context_ = std::move(*ctx);
    LS_RETURN_IF_ERROR(stream->own_context_->MakeCurrent());
    get_proc = OffscreenContext::GetProcFn();
  }
  const std::uint64_t noise_seed = ForkCameraSeeds(seed).noise;
  auto camera = CameraSim::Create(scenario.camera, world, scenario.world.appearance, noise_seed,
                                  WorldTextureSeed(scenario), get_proc);
  if (!camera.ok()) return Status(camera.status().code(), "camera: " + camera.status().message());
  stream->camera_ = std::move(*camera);
  stream->truth_.reserve(stream->stamps_.size());
  if (!stream->stamps_.empty()) LS_RETURN_IF_ERROR(stream->Start(0));
  return stream;
}

Status CameraStream::Start(std::size_t i) {
  const double t = StampToSeconds(stamps_[i]);
  const MotionState state = motion_.StateAt(t);
  const Pose2 pose = state.T_world_base;
  const std::vector<CameraPerson> people = PeopleAt(people_, walked_m_, t, scenario_.camera.person_height_m);
  LS_ASSIGN_OR_RETURN(CameraSim::Rendered rendered,
                      camera_->Render(stamps_[i], pose, people, {state.v_mps, state.omega_rps}));
  pending_ = std::async(std::launch::async,
                        [sim = camera_.get(), r = std::move(rendered)]() mutable { return sim->Finish(std::move(r)); });
  truth_.push_back({stamps_[i], camera_->CountVisible(pose, people, world_.grid())});
  return Status::Ok();
}

Expected<RgbdFrame> CameraStream::Take() {
  // Frame next_ has its noise added on a worker; render the next one meanwhile.
  std::optional<CameraSim::Rendered> ahead;
  const std::size_t after = next_ + 1;
  Pose2 pose_after;
  std::vector<CameraPerson> people_after;
  if (after < stamps_.size()) {
    const double t = StampToSeconds(stamps_[after]);
    const MotionState state = motion_.StateAt(t);
    pose_after = state.T_world_base;
    people_after = PeopleAt(people_, walked_m_, t, scenario_.camera.person_height_m);
    auto rendered = camera_->Render(stamps_[after], pose_after, people_after, {state.v_mps, state.omega_rps});
    if (!rendered.ok()) return rendered.status();
    ahead = std::move(*rendered);
  }
  RgbdFrame frame = pending_.get();
  ++next_;
  if (ahead) {
    pending_ = std::async(std::launch::async,
                          [sim = camera_.get(), r = std::move(*ahead)]() mutable { return sim->Finish(std::move(r)); });
    truth_.push_back({stamps_[after], camera_->CountVisible(pose_after, people_after, world_.grid())});
  }
  return frame;
}

// ---- all sensors, merged ----

SensorStreams::SensorStreams(const Scenario& scenario, const World& world, const RobotMotion& motion,
                             const std::vector<PersonTrack>& people, const ComponentSeeds& seeds)
    : scenario_(scenario), world_(world), motion_(motion), people_(people) {
  const double d = scenario.settings.duration_s;
  if (scenario.lidar.enabled) {
    lidar_.emplace(scenario.lidar, seeds.lidar);
    scans_.stamps = SampleStamps(scenario.lidar.rate_hz, d);
    mounts_.T_base_laser = lidar_->T_base_laser();
  }
  if (scenario.odometry.enabled) {
    odometry_.emplace(scenario.odometry, seeds.odometry);
    odom_.stamps = SampleStamps(scenario.odometry.rate_hz, d);
  }
  if (scenario.imu.enabled) {
    imu_.emplace(scenario.imu, seeds.imu);
    imu_samples_.stamps = SampleStamps(scenario.imu.rate_hz, d);
    mounts_.T_base_imu = imu_->T_base_imu();
  }
  truth_.stamps = SampleStamps(scenario.settings.ground_truth_rate_hz, d);
  total_ = scans_.stamps.size() + odom_.stamps.size() + imu_samples_.stamps.size() + truth_.stamps.size();
}

Expected<std::unique_ptr<SensorStreams>> SensorStreams::Create(const Scenario& scenario, const World& world,
                                                               const RobotMotion& motion,
                                                               const std::vector<PersonTrack>& people,
                                                               const ComponentSeeds& seeds, const GlGetProcFn* gl) {
  std::unique_ptr<SensorStreams> streams(new SensorStreams(scenario, world, motion, people, seeds));
  if (scenario.camera.enabled) {
    LS_ASSIGN_OR_RETURN(streams->camera_, CameraStream::Create(scenario, world, motion, people, seeds.camera, gl));
    streams->total_ += streams->camera_->frames();
  }
  return streams;
}

bool SensorStreams::done() const { return produced_ >= total_; }

double SensorStreams::Fraction() const {
  return total_ == 0 ? 1.0 : static_cast<double>(produced_) / static_cast<double>(total_);
}

std::vector<CameraTruth> SensorStreams::camera_truth() const {
  return camera_ ? camera_->truth() : std::vector<CameraTruth>{};
}

// The people as circles where they are at each scan's time.
LaserScan SensorStreams::NextScan() {
  const Timestamp stamp = scans_.stamps[scans_.next++];
  const double t = StampToSeconds(stamp);
  std::vector<Circle> people(people_.size());
  for (std::size_t p = 0; p < people.size(); ++p) people[p] = {people_[p].PositionAt(t), people_[p].radius_m};
  return lidar_->Scan(stamp, motion_.PoseAt(t), world_, people);
}

// Wheel odometry: the driven motion between consecutive stamps, with drift.
Odometry SensorStreams::NextOdometry() {
  const std::size_t i = odom_.next++;
  if (i == 0) return odometry_->Start(odom_.stamps[0]);
  const double t0 = StampToSeconds(odom_.stamps[i - 1]), t1 = StampToSeconds(odom_.stamps[i]);
  return odometry_->Step(odom_.stamps[i], motion_.DrivenMotion(t0, t1), t1 - t0);
}

Imu SensorStreams::NextImu() {
  const Timestamp stamp = imu_samples_.stamps[imu_samples_.next++];
  return imu_->Sample(stamp, motion_.StateAt(StampToSeconds(stamp)), 1.0 / scenario_.imu.rate_hz);
}

GroundTruthPose SensorStreams::NextTruth() {
  const Timestamp stamp = truth_.stamps[truth_.next++];
  return {stamp, Pose3::FromPose2(motion_.PoseAt(StampToSeconds(stamp)))};
}

Expected<SensorEvent> SensorStreams::Next() {
  const auto at = [](const Cursor& c) { return c.done() ? kNone : c.stamps[c.next]; };
  const Timestamp ta = at(scans_), tb = at(odom_), tc = at(imu_samples_), te = at(truth_);
  const Timestamp td = camera_ && !camera_->done() ? camera_->next_stamp() : kNone;
  const Timestamp t = std::min({ta, tb, tc, td, te});
  ++produced_;
  if (ta == t) return SensorEvent(NextScan());
  if (tb == t) return SensorEvent(NextOdometry());
  if (tc == t) return SensorEvent(NextImu());
  if (td == t) {
    LS_ASSIGN_OR_RETURN(RgbdFrame frame, camera_->Take());
    if (Covered(frame.stamp)) Blacken(&frame);
    return SensorEvent(std::move(frame));
  }
  return SensorEvent(NextTruth());
}

}  // namespace locstudio::sim_internal
