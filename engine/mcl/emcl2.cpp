#include "engine/mcl/emcl2.h"

#include "engine/mcl/laser_model.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

const FieldTable<Emcl2Config>& Emcl2Config::Fields() {
  using C = Emcl2Config;
  static const auto table =
      FieldTable<C>()
          .Int("num_particles", &C::num_particles, "", 1, 1000000, "number of particles")
          .Double("alpha_threshold", &C::alpha_threshold, "", 0, 1, "expansion reset when alpha is below")
          .Enum("alpha_mode", &C::alpha_mode,
                {{"non_penetration", Emcl2AlphaMode::kNonPenetration}, {"likelihood", Emcl2AlphaMode::kLikelihood}},
                "alpha: emcl2's non-penetration rate, or emcl's mean beam likelihood")
          .Double("open_space_threshold", &C::open_space_threshold, "", 0, 1,
                  "likelihood mode: no reset unless this fraction of beams is valid")
          .Double("expansion_radius_position", &C::expansion_radius_position, "m", 0, 100,
                  "largest position change of a particle in an expansion reset")
          .Double("expansion_radius_orientation", &C::expansion_radius_orientation, "rad", 0, M_PI,
                  "largest yaw change of a particle in an expansion reset")
          .Double("extraction_rate", &C::extraction_rate, "", 1e-6, 1,
                  "fraction of particles checked for wall penetration")
          .Double("range_threshold", &C::range_threshold, "rad", 0, 2 * M_PI,
                  "a particle is wrong when its penetrating beams span this angle")
          .Bool("sensor_reset", &C::sensor_reset, "drag penetrating particles back from walls")
          .Double("odom_fw_dev_per_fw", &C::odom_fw_dev_per_fw, "m/m", 0, 10,
                  "forward noise std per sqrt of forward motion")
          .Double("odom_fw_dev_per_rot", &C::odom_fw_dev_per_rot, "m/rad", 0, 10,
                  "forward noise std per sqrt of rotation")
          .Double("odom_rot_dev_per_fw", &C::odom_rot_dev_per_fw, "rad/m", 0, 10,
                  "rotation noise std per sqrt of forward motion")
          .Double("odom_rot_dev_per_rot", &C::odom_rot_dev_per_rot, "rad/rad", 0, 10,
                  "rotation noise std per sqrt of rotation")
          .Double("laser_likelihood_max_dist", &C::laser_likelihood_max_dist, "m", 0.001, 50,
                  "radius of the likelihood kernel around obstacles")
          .Int("scan_increment", &C::scan_increment, "", 1, 100000, "use every n-th beam")
          .Double("laser_min_range", &C::laser_min_range, "m", -1, 1000,
                  "readings at or below are invalid; <= 0 uses the scan's range_min")
          .Double("laser_max_range", &C::laser_max_range, "m", -1, 1000000,
                  "readings at or beyond are invalid; <= 0 uses the scan's range_max")
          .Double("update_min_d", &C::update_min_d, "m", 0, 100,
                  "translation that triggers a filter update (0 and update_min_a 0: every scan)")
          .Double("update_min_a", &C::update_min_a, "rad", 0, 2 * M_PI, "rotation that triggers a filter update");
  return table;
}

Status Emcl2Config::Validate() const {
  if (laser_max_range > 0.0 && laser_min_range > 0.0 && laser_min_range >= laser_max_range) {
    return InvalidArgument("laser_min_range: must be below laser_max_range");
  }
  return Status::Ok();
}

Emcl2::Emcl2(std::shared_ptr<const OccupancyGrid> map, const Emcl2Config& config, std::uint64_t seed)
    : ParticleFilter(map,
                     {"emcl2", static_cast<std::size_t>(config.num_particles), config.update_min_d, config.update_min_a,
                      /*free_max=*/50},
                     seed),
      config_(config),
      scan_model_(*map, config.laser_likelihood_max_dist) {}

Expected<std::unique_ptr<Emcl2>> Emcl2::Create(std::shared_ptr<const OccupancyGrid> map, const Emcl2Config& config,
                                               std::uint64_t seed) {
  LS_RETURN_IF_ERROR(CheckFilterInputs(config, map.get(), "emcl2"));
  return std::unique_ptr<Emcl2>(new Emcl2(std::move(map), config, seed));
}

void Emcl2::Move(const Pose2& motion) {
  // emcl2 Mcl::motionUpdate + OdomModel::setDev + Pose::move.
  const double fw = motion.translation().norm();
  const double rot = motion.yaw();
  if (fw == 0.0 && rot == 0.0) return;
  const double direction = fw > 0.0 ? std::atan2(motion.y(), motion.x()) : 0.0;
  const double ff = config_.odom_fw_dev_per_fw, fr = config_.odom_fw_dev_per_rot;
  const double rf = config_.odom_rot_dev_per_fw, rr = config_.odom_rot_dev_per_rot;
  const double fw_dev = std::sqrt(fw * ff * ff + std::abs(rot) * fr * fr);
  const double rot_dev = std::sqrt(fw * rf * rf + std::abs(rot) * rr * rr);
  for (auto& p : particles_) {
    const double fw_noise = rng_.Gaussian(0.0, fw_dev);
    const double rot_noise = rng_.Gaussian(0.0, rot_dev);
    const double heading = p.pose.yaw() + direction + rot_noise;
    p.pose = Pose2(p.pose.x() + (fw + fw_noise) * std::cos(heading), p.pose.y() + (fw + fw_noise) * std::sin(heading),
                   p.pose.yaw() + rot + rot_noise);
  }
}

void Emcl2::Weigh() { scan_model_.Weigh(&particles_); }

void Emcl2::WeighBeforeSensorResets() {
  for (auto& m : moved_) std::swap(particles_[m.index].pose, m.pose);
  Weigh();
  for (auto& m : moved_) std::swap(particles_[m.index].pose, m.pose);
}

double Emcl2::NonPenetrationRate() {
  const std::size_t n = particles_.size();
  const auto skip = static_cast<std::size_t>(std::max(1.0, std::round(1.0 / config_.extraction_rate)));
  std::size_t counter = 0, penetrating = 0;
  moved_.clear();
  for (std::size_t i = shift_ % skip; i < n; i += skip) {
    ++counter;
    const bool reverse = rng_.Uniform() < 0.5;
    const Pose2 before = particles_[i].pose;
    if (scan_model_.WallConflict(&particles_[i].pose, config_.range_threshold, config_.sensor_reset, reverse)) {
      ++penetrating;
      if (config_.sensor_reset) moved_.push_back({i, before});
    }
  }
  ++shift_;
  sensor_resets_ = config_.sensor_reset ? penetrating : 0;
  return counter == 0 ? 1.0 : static_cast<double>(counter - penetrating) / static_cast<double>(counter);
}

void Emcl2::ExpansionReset() {
  const double w = 1.0 / static_cast<double>(particles_.size());
  const double rp = config_.expansion_radius_position, ro = config_.expansion_radius_orientation;
  for (auto& p : particles_) {
    const double length = rng_.Uniform(-rp, rp);
    const double direction = rng_.Uniform(-M_PI, M_PI);
    const double dyaw = rng_.Uniform(-ro, ro);
    p.pose = Pose2(p.pose.x() + length * std::cos(direction), p.pose.y() + length * std::sin(direction),
                   p.pose.yaw() + dyaw);
    p.weight = w;
  }
}

bool Emcl2::WeighAndTestForReset(std::size_t valid_beams) {
  NormalizeWeights(particles_);
  sensor_resets_ = 0;
  moved_.clear();
  switch (config_.alpha_mode) {
    case Emcl2AlphaMode::kLikelihood: {
      // emcl (v1): alpha = sum_i w_i L(z | x_i) / valid beams, and a reset
      // only where enough of the beams are valid (not open space).
      Weigh();
      double sum = 0.0;
      for (const auto& p : particles_) sum += p.weight;
      alpha_ = sum / static_cast<double>(valid_beams);
      return alpha_ < config_.alpha_threshold && scan_model_.valid_fraction() > config_.open_space_threshold;
    }
    case Emcl2AlphaMode::kNonPenetration: break;
  }
  // emcl2 weighs first and then checks for penetration. The check reads
  // only poses, so it goes first here, and the weighing is skipped when an
  // expansion reset (which sets every weight anew) follows. A particle the
  // sensor reset moved is weighed at the pose it had, as in emcl2.
  alpha_ = NonPenetrationRate();
  const bool expand = alpha_ < config_.alpha_threshold;
  if (!expand) WeighBeforeSensorResets();
  return expand;
}

FilterUpdate Emcl2::Update(const Pose2& motion, const LaserScan& scan) {
  FilterUpdate r;
  if (!BeginUpdate(motion, &r)) return r;
  Move(motion);  // Mcl::motionUpdate
  const std::size_t valid =
      scan_model_.SetScan(scan, config_.laser_min_range, config_.laser_max_range, config_.scan_increment);
  r.beams = static_cast<int>(valid);
  if (valid == 0) {  // emcl2: nothing to weigh with
    UpdateEstimate();
    return r;
  }
  // ExpResetMcl2::sensorUpdate:
  //   1. w_i *= L(z | x_i)                      (Particle::likelihood)
  //   2. alpha = nonPenetrationRate()           (sensor resets conflicting particles)
  //   3. if alpha < alpha_threshold: expansionReset(), then w_i *= L(z | x_i) again
  //   4. if normalizeBelief() > 1e-6: resampling()
  const bool expand = WeighAndTestForReset(valid);  // 1, 2
  if (expand) {                                     // 3
    ExpansionReset();
    Weigh();
  }
  const double sum = NormalizeWeights(particles_);  // 4
  r.ess = EffectiveSampleSize(particles_);
  r.weighed = static_cast<int>(particles_.size());
  if (sum > 1e-6) {
    LowVarianceResample(particles_, particles_.size(), rng_, &scratch_, /*keep_weights=*/true);
    particles_.swap(scratch_);
    r.resampled = true;
  }
  r.emcl_alpha = alpha_;
  r.reset = expand;
  r.sensor_resets = static_cast<int>(sensor_resets_);
  UpdateEstimate();
  return r;
}

}  // namespace locstudio
