// GIST retrieval on a simulated loop driven twice (the global-relocalization
// paper's use of it, section 5.1): the keyframes of the first half of the
// log — one every 0.5 m travelled or 15° turned, the paper's Δx with a
// rotation threshold (section 4) — are the library; every camera frame of
// the second half is a query, and the first keyframe retrieved (L2, Eq. 1)
// lie within 1 m of the query's true pose. Queries count where the library
// holds a keyframe within 1 m and 45° of them (a place seen from the other
// way looks different). On the bundled presets with the camera at 3 Hz:
//  * fast-textureless: two laps of a loop past plain walls, the hard case
//    for appearance. Measured: first within 1 m 83.0 %, among the first
//    five 98.9 % (188 queries). The bounds below are regression guards
//    under those figures; 90 % first is not reached on plain walls, which
//    is why relocalization takes the top n and checks them against the
//    grid (the paper's sections 5.2-5.3).
//  * the office of office-kidnap (posters on the room walls, plain
//    tables: the paper's office room) toured twice the same way, without
//    the kidnaps: the acceptance case. Measured: first within 1 m 97.9 %,
//    among the first five 98.7 % (385 queries, 133 keyframes); bound 90 %.
//  * office-kidnap: posters, but its kidnaps teleport the robot, so few
//    places of the second half were seen the same way in the first
//    (28 of 241 queries); of those 60.7 % find one within 1 m first, and
//    the first five add none: the rest look like another part of the room.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "engine/sim/motion_plan.h"
#include "engine/sim/scenario.h"
#include "engine/sim/simulator.h"
#include "engine/vision/gist.h"
#include "engine/vision/gist_index.h"

namespace locstudio {
namespace {

struct Frame {
  Eigen::Vector2d xy;
  double yaw = 0.0;
  Timestamp stamp = 0;
  GistDescriptor gist;
};

std::string PresetPath(const std::string& preset) {
  const char* src = std::getenv("LOCSTUDIO_SOURCE_DIR");
  return std::string(src != nullptr && *src != '\0' ? src : LOCSTUDIO_TEST_SOURCE_DIR) + "/projects/" + preset +
         "/scenario.yaml";
}

// The camera frames of the preset (at 3 Hz) with their true planar poses
// and GIST; `change` edits the scenario first.
std::vector<Frame> Frames(const std::string& preset, const std::function<void(Scenario*)>& change = {}) {
  auto scenario = LoadScenarioFile(PresetPath(preset));
  EXPECT_TRUE(scenario.ok()) << scenario.status().message();
  if (!scenario.ok()) return {};
  if (change) change(&*scenario);
  scenario->camera.enabled = true;
  scenario->camera.rate_hz = 3.0;
  auto sim = Simulate(*scenario);
  EXPECT_TRUE(sim.ok()) << sim.status().message();
  if (!sim.ok()) return {};
  const auto truth = sim->log.All<GroundTruthPose>();
  auto gist = GistExtractor::Create({});
  EXPECT_TRUE(gist.ok());
  std::vector<Frame> out;
  std::size_t g = 0;
  for (const RgbdFrame* f : sim->log.All<RgbdFrame>()) {
    while (g + 1 < truth.size() && std::llabs(truth[g + 1]->stamp - f->stamp) <= std::llabs(truth[g]->stamp - f->stamp))
      ++g;
    auto rgb = f->Rgb();
    EXPECT_TRUE(rgb.ok());
    if (!rgb.ok()) continue;
    auto d = gist->Compute(**rgb);
    EXPECT_TRUE(d.ok()) << d.status().message();
    if (!d.ok()) continue;
    const Pose2 p = truth[g]->T_world_base.ToPose2();
    out.push_back({p.translation(), p.yaw(), f->stamp, *d});
  }
  return out;
}

double AngleDiff(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * M_PI)); }

struct Retrieval {
  int keyframes = 0, queries = 0, hits = 0, hits5 = 0, reachable = 0;
};

Retrieval RetrieveSecondHalf(const std::vector<Frame>& frames) {
  Retrieval r;
  if (frames.empty()) return r;
  const Timestamp half = frames.front().stamp + (frames.back().stamp - frames.front().stamp) / 2;
  GistIndex index(kGistSize);
  std::vector<const Frame*> library;
  const Frame* last = nullptr;
  for (const Frame& f : frames) {
    if (f.stamp >= half) break;
    if (last != nullptr && (f.xy - last->xy).norm() < 0.5 && AngleDiff(f.yaw, last->yaw) < 15.0 * M_PI / 180.0)
      continue;
    EXPECT_TRUE(index.Add(f.gist.values, static_cast<std::int64_t>(library.size())).ok());
    library.push_back(&f);
    last = &f;
  }
  r.keyframes = static_cast<int>(library.size());
  for (const Frame& q : frames) {
    if (q.stamp < half) continue;
    ++r.queries;
    bool any = false;
    for (const Frame* k : library) {
      any = any || ((k->xy - q.xy).norm() <= 1.0 && AngleDiff(k->yaw, q.yaw) <= M_PI / 4.0);
    }
    if (!any) continue;  // a place (and view) the first half never saw
    ++r.reachable;
    auto top = index.TopN(q.gist.values, 5);
    EXPECT_TRUE(top.ok());
    if (!top.ok()) continue;
    const auto near = [&](const GistMatch& m) {
      return (library[static_cast<std::size_t>(m.id)]->xy - q.xy).norm() <= 1.0;
    };
    if (!top->empty() && near(top->front())) ++r.hits;
    for (const GistMatch& m : *top) {
      if (near(m)) {
        ++r.hits5;
        break;
      }
    }
  }
  return r;
}

void ExpectRetrieval(const std::string& preset, double min_share, double min_share5,
                     const std::function<void(Scenario*)>& change = {}) {
  const Retrieval r = RetrieveSecondHalf(Frames(preset, change));
  ASSERT_GT(r.queries, 0);
  ASSERT_GT(r.reachable, 0);
  const double share = static_cast<double>(r.hits) / r.reachable;
  const double share5 = static_cast<double>(r.hits5) / r.reachable;
  std::printf(
      "%s: %d keyframes, %d queries (%d with a keyframe within 1 m and 45 deg); of those, within 1 m first %d = %.1f "
      "%%, "
      "among the first 5 %d = %.1f %%\n",
      preset.c_str(), r.keyframes, r.queries, r.reachable, r.hits, 100.0 * share, r.hits5, 100.0 * share5);
  ::testing::Test::RecordProperty("top1_within_1m_share", std::to_string(share));
  EXPECT_GE(share, min_share) << preset;
  EXPECT_GE(share5, min_share5) << preset;
}

TEST(GistRetrievalLoop, TheSecondLapOfThePlainLoopFindsAKeyframeWithinAMetreFirst) {
  ExpectRetrieval("fast-textureless", 0.8, 0.95);
}

// The office of office-kidnap (posters on the room walls, plain tables, as
// the paper's office room) toured twice without kidnaps: the hallway, room
// S1, room N2 and back, the same way both laps.
TEST(GistRetrievalLoop, TheSecondLapOfTheOfficeTourFindsAKeyframeWithinAMetreFirst) {
  ExpectRetrieval("office-kidnap", 0.9, 0.95, [](Scenario* s) {
    s->kidnaps.clear();
    const std::vector<Waypoint> lap(s->waypoints.begin(), s->waypoints.begin() + 13);  // [2, 8] .. S1 .. N2 .. [12, 8]
    s->waypoints.clear();
    for (int i = 0; i < 2; ++i) s->waypoints.insert(s->waypoints.end(), lap.begin(), lap.end());
    s->waypoints.push_back(lap.front());
    // Until the robot is back at the start (no frames of it standing there).
    std::vector<LegPoint> points;
    for (std::size_t i = 1; i < s->waypoints.size(); ++i) {
      points.push_back({{s->waypoints[i].x_m, s->waypoints[i].y_m}, 0.0, 0.0, static_cast<int>(i)});
    }
    const Eigen::Vector2d a(s->waypoints[0].x_m, s->waypoints[0].y_m);
    const Eigen::Vector2d d = points.front().p - a;
    const auto plan = PlanLeg(Pose2(a.x(), a.y(), std::atan2(d.y(), d.x())), 0.0, 0.0, points, s->robot);
    s->settings.duration_s = plan.back().t0_s + plan.back().duration_s;
  });
}

TEST(GistRetrievalLoop, TheSecondHalfOfTheOfficeFindsAKeyframeWithinAMetreFirst) {
  ExpectRetrieval("office-kidnap", 0.5, 0.5);
}

}  // namespace
}  // namespace locstudio
