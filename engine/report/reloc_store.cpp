// Relocalization attempts to and from JSON (nlohmann's ADL hooks).

#include "engine/report/reloc_store.h"

#include <nlohmann/json.hpp>

namespace locstudio {

void to_json(nlohmann::json& j, const Pose2& p) { j = {p.x(), p.y(), p.yaw()}; }
void from_json(const nlohmann::json& j, Pose2& p) {
  p = Pose2(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
}

void to_json(nlohmann::json& j, const Scan2MapScore& s) {
  j = {{"score", s.score}, {"checked", s.checked}, {"hits", s.hits}, {"beams", s.beams}};
}
void from_json(const nlohmann::json& j, Scan2MapScore& s) {
  j.at("score").get_to(s.score), j.at("checked").get_to(s.checked), j.at("hits").get_to(s.hits);
  j.at("beams").get_to(s.beams);
}

void to_json(nlohmann::json& j, const RelocMatch& m) {
  j = {{"keyframe", m.keyframe}, {"id", m.id}, {"d_rs", m.distance}, {"d_nrs", m.d_nrs}, {"pose", m.pose}};
}
void from_json(const nlohmann::json& j, RelocMatch& m) {
  j.at("keyframe").get_to(m.keyframe), j.at("id").get_to(m.id), j.at("d_rs").get_to(m.distance);
  j.at("d_nrs").get_to(m.d_nrs), j.at("pose").get_to(m.pose);
}

void to_json(nlohmann::json& j, const KeyframeCluster& k) {
  j = {{"centre", k.centre},
       {"members", k.members},
       {"mean", {k.mean.x(), k.mean.y()}},
       {"range_m", k.range_m},
       {"observations", k.observations},
       {"age", k.age},
       {"centre_pose", k.centre_pose},
       {"centre_d_rs", k.centre_distance}};
}
void from_json(const nlohmann::json& j, KeyframeCluster& k) {
  j.at("centre").get_to(k.centre), j.at("members").get_to(k.members);
  k.mean = Eigen::Vector2d(j.at("mean").at(0).get<double>(), j.at("mean").at(1).get<double>());
  j.at("range_m").get_to(k.range_m), j.at("observations").get_to(k.observations), j.at("age").get_to(k.age);
  j.at("centre_pose").get_to(k.centre_pose), j.at("centre_d_rs").get_to(k.centre_distance);
}

void to_json(nlohmann::json& j, const RelocCandidate& c) {
  j = {{"cluster", c.cluster},
       {"keyframe", c.keyframe},
       {"pnp_matches", c.pnp_matches},
       {"pnp_inliers", c.pnp_inliers},
       {"pnp_refined", c.pnp_refined},
       {"rough", c.rough},
       {"pose", c.pose},
       {"scan", c.scan}};
}
void from_json(const nlohmann::json& j, RelocCandidate& c) {
  j.at("cluster").get_to(c.cluster), j.at("keyframe").get_to(c.keyframe), j.at("pnp_matches").get_to(c.pnp_matches);
  j.at("pnp_inliers").get_to(c.pnp_inliers), j.at("pnp_refined").get_to(c.pnp_refined);
  j.at("rough").get_to(c.rough), j.at("pose").get_to(c.pose), j.at("scan").get_to(c.scan);
}

namespace {

nlohmann::json ObservationJson(const RelocObservation& o) {
  nlohmann::json j = {{"stamp", o.stamp},
                      {"top", o.top},
                      {"worst_d_rs", o.worst_distance},
                      {"clusters", o.clusters},
                      {"new_clusters", o.new_clusters},
                      {"stable_observations", o.stable_observations},
                      {"ms", {o.gist_ms, o.retrieval_ms, o.cluster_ms}}};
  j["stable_place"] = o.stable_place ? nlohmann::json(*o.stable_place) : nlohmann::json(nullptr);
  return j;
}

RelocObservation ParseObservation(const nlohmann::json& j) {
  RelocObservation o;
  j.at("stamp").get_to(o.stamp), j.at("top").get_to(o.top), j.at("worst_d_rs").get_to(o.worst_distance);
  j.at("clusters").get_to(o.clusters), j.at("new_clusters").get_to(o.new_clusters);
  j.at("stable_observations").get_to(o.stable_observations);
  if (!j.at("stable_place").is_null()) o.stable_place = j.at("stable_place").get<Pose2>();
  const auto& ms = j.at("ms");
  o.gist_ms = ms.at(0).get<double>(), o.retrieval_ms = ms.at(1).get<double>(), o.cluster_ms = ms.at(2).get<double>();
  return o;
}

nlohmann::json AttemptJson(const RelocAttempt& a) {
  const PoseJudgement& g = a.judgement;
  return {{"stamp", a.stamp},
          {"trigger", a.trigger},
          {"observation", ObservationJson(a.observation)},
          {"candidates", a.candidates},
          {"current", a.current ? nlohmann::json(*a.current) : nlohmann::json(nullptr)},
          {"current_scan", a.current_scan ? nlohmann::json(*a.current_scan) : nlohmann::json(nullptr)},
          {"judgement",
           {{"accepted", g.accepted},
            {"d_pose_m", g.d_pose_m},
            {"t_pose_m", g.t_pose_m},
            {"judged", g.judged},
            {"below_least", g.below_least}}},
          {"slide", a.slide_lost_beams
                        ? nlohmann::json{{"lost_beams", *a.slide_lost_beams}, {"direction", a.slide_direction_rad}}
                        : nlohmann::json(nullptr)},
          {"accepted", a.accepted},
          {"pose", a.pose},
          {"reason", a.reason},
          {"ms", {{"orb", a.orb_ms}, {"pnp", a.pnp_ms}, {"scan", a.scan_ms}, {"total", a.total_ms}}}};
}

RelocAttempt ParseAttempt(const nlohmann::json& j) {
  RelocAttempt a;
  j.at("stamp").get_to(a.stamp), j.at("trigger").get_to(a.trigger);
  a.observation = ParseObservation(j.at("observation"));
  j.at("candidates").get_to(a.candidates);
  if (!j.at("current").is_null()) a.current = j.at("current").get<Pose2>();
  if (!j.at("current_scan").is_null()) a.current_scan = j.at("current_scan").get<Scan2MapScore>();
  const auto& g = j.at("judgement");
  g.at("accepted").get_to(a.judgement.accepted), g.at("d_pose_m").get_to(a.judgement.d_pose_m);
  g.at("t_pose_m").get_to(a.judgement.t_pose_m), g.at("judged").get_to(a.judgement.judged);
  g.at("below_least").get_to(a.judgement.below_least);
  // Stored before the pinned-pose rule: no "slide".
  if (const auto slide = j.find("slide"); slide != j.end() && !slide->is_null()) {
    a.slide_lost_beams = slide->at("lost_beams").get<int>();
    slide->at("direction").get_to(a.slide_direction_rad);
  }
  j.at("accepted").get_to(a.accepted), j.at("pose").get_to(a.pose), j.at("reason").get_to(a.reason);
  const auto& ms = j.at("ms");
  ms.at("orb").get_to(a.orb_ms), ms.at("pnp").get_to(a.pnp_ms), ms.at("scan").get_to(a.scan_ms);
  ms.at("total").get_to(a.total_ms);
  return a;
}

}  // namespace

std::string RelocAttemptsJson(const std::vector<RelocAttempt>& attempts) {
  nlohmann::json j = {{"schema_version", 1}, {"attempts", nlohmann::json::array()}};
  for (const RelocAttempt& a : attempts) j["attempts"].push_back(AttemptJson(a));
  return j.dump(1) + "\n";
}

Expected<std::vector<RelocAttempt>> ParseRelocAttemptsJson(const std::string& text, const std::string& file) {
  std::vector<RelocAttempt> out;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    for (const auto& a : j.at("attempts")) out.push_back(ParseAttempt(a));
  } catch (const nlohmann::json::exception& e) {
    return ParseError(file, 0, std::string("relocalization attempts: ") + e.what());
  }
  return out;
}

}  // namespace locstudio
