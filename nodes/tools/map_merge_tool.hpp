// map_tool merge A B --out C: B's landmarks moved into A's frame (by --transform, or found by
// the relocalisation search) and merged into A (matching/map_merge.hpp).
#pragma once

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.hpp"
#include "json.hpp"
#include "signature_slam/common/yaml_params.hpp"
#include "signature_slam/matching/map_merge.hpp"
#include "signature_slam/matching/relocalization.hpp"
#include "signature_slam/pipeline/pipeline.hpp"

namespace signature_slam::cli {

// X,Y,YAW (planar) or X,Y,Z,QX,QY,QZ,QW.
inline Eigen::Isometry3d parse_transform(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    try {
      v.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v.back()))
      throw std::invalid_argument("--transform: '" + item + "' is not a number");
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (v.size() == 3) {
    T.translation() = Eigen::Vector3d(v[0], v[1], 0.0);
    T.linear() = Eigen::AngleAxisd(v[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return T;
  }
  const Eigen::Quaterniond q(v.size() == 7 ? v[6] : 0.0, v.size() == 7 ? v[3] : 0.0,
                             v.size() == 7 ? v[4] : 0.0, v.size() == 7 ? v[5] : 0.0);
  if (v.size() != 7 || std::abs(q.norm() - 1.0) > 1e-3)
    throw std::invalid_argument("--transform takes X,Y,YAW or X,Y,Z,QX,QY,QZ,QW (unit quaternion)");
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  T.linear() = q.normalized().toRotationMatrix();
  return T;
}

inline bool same_landmarks(const std::vector<Landmark>& a, const std::vector<Landmark>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Landmark &x = a[i], &y = b[i];
    if (x.id != y.id || x.mean != y.mean || x.covariance != y.covariance ||
        x.colour_probs != y.colour_probs || x.lambda != y.lambda || x.weight != y.weight ||
        x.first_seen != y.first_seen || x.last_seen != y.last_seen ||
        x.observations != y.observations) {
      return false;
    }
  }
  return true;
}

// T_A_B: given, or found by searching A for B's landmarks. Throws when none is consistent.
inline Eigen::Isometry3d transform_between(const std::vector<Landmark>& a,
                                           const std::vector<Landmark>& b, const Args& args,
                                           const PipelineConfig& config, std::size_t& matches) {
  if (args.has("transform")) return parse_transform(args.get("transform"));
  if (a.empty() || b.empty()) return Eigen::Isometry3d::Identity();  // nothing to align
  const double s2 = config.pipeline.map_landmark_std * config.pipeline.map_landmark_std;
  std::vector<QueryLandmark> query;
  for (const Landmark& lm : b) query.push_back({lm, s2 * Eigen::Matrix3d::Identity()});
  const Relocalizer relocalizer(config.relocalization, config.decision, config.ekf.model());
  const RelocalizationResult found = relocalizer.search(query, a, s2);
  if (!found.found) {
    throw std::runtime_error("no consistent transform between the maps (" + found.message +
                             "); give one with --transform");
  }
  matches = found.matches.size();
  return found.T_map_query;
}

inline int merge(const std::string& path_a, const std::string& path_b, const Args& args) {
  const std::string out = args.require("out");
  PipelineConfig config;
  if (args.has("config"))
    config = load_pipeline_config(YamlParamSource::from_file(args.get("config")));
  MapStore a = MapStore::load(path_a);
  const MapStore b = MapStore::load(path_b);
  if (a.colour_bins() >= 0 && b.colour_bins() >= 0 && a.colour_bins() != b.colour_bins()) {
    throw std::invalid_argument(path_b + " has " + std::to_string(b.colour_bins()) +
                                " colour bins, " + path_a + " " + std::to_string(a.colour_bins()));
  }
  const std::vector<Landmark> la = a.all(), lb = b.all();
  JsonObject json;
  if (same_landmarks(la, lb)) {
    std::printf("map_tool: %s holds the same landmarks as %s: nothing to merge\n", path_b.c_str(),
                path_a.c_str());
    a.save(out);
    json.add("landmarks", a.size()).add("merged", 0).add("added", 0).add("unchanged", a.size());
    std::printf("%s\n", json.str().c_str());
    return 0;
  }
  std::size_t matches = 0;
  const Eigen::Isometry3d T = transform_between(la, lb, args, config, matches);
  const MapMergeResult r = merge_maps(a, transformed(lb, T), config.decision);
  a.save(out);
  const Eigen::Quaterniond q(T.linear());
  std::printf(
      "map_tool: %zu landmarks of %s merged, %zu taken over, %zu unchanged, %zu added: "
      "%zu landmarks in %s\n",
      r.merged, path_b.c_str(), r.replaced, r.unchanged, r.added, a.size(), out.c_str());
  json.add("landmarks", a.size()).add("merged", r.merged).add("replaced", r.replaced);
  json.add("unchanged", r.unchanged).add("added", r.added).add("search_matches", matches);
  JsonObject t;
  t.add("x", T.translation().x()).add("y", T.translation().y()).add("z", T.translation().z());
  t.add("qx", q.x()).add("qy", q.y()).add("qz", q.z()).add("qw", q.w());
  json.add("T_A_B", t);
  std::printf("%s\n", json.str().c_str());
  return 0;
}

}  // namespace signature_slam::cli
