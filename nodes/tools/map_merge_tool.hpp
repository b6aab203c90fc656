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
#include "config_file.hpp"
#include "json.hpp"
#include "pose_text.hpp"
#include "signature_slam/matching/map_merge.hpp"
#include "signature_slam/matching/relocalization.hpp"
#include "signature_slam/pipeline/pipeline.hpp"

namespace signature_slam::cli {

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
                                           const std::vector<Landmark>& b,
                                           const std::string& transform,
                                           const Validated<PipelineConfig>& config,
                                           std::size_t& matches) {
  if (!transform.empty()) return parse_pose("--transform", transform);
  if (a.empty() || b.empty()) return Eigen::Isometry3d::Identity();  // nothing to align
  const double s2 = config->pipeline.map_landmark_std * config->pipeline.map_landmark_std;
  std::vector<QueryLandmark> query;
  for (const Landmark& lm : b) query.push_back({lm, s2 * Eigen::Matrix3d::Identity()});
  const Relocalizer relocalizer(config.section(&PipelineConfig::relocalization),
                                config.section(&PipelineConfig::decision), config->ekf.model());
  const RelocalizationResult found = relocalizer.search(query, a, s2);
  if (!found.found) {
    throw std::runtime_error("no consistent transform between the maps (" + found.message +
                             "); give one with --transform");
  }
  matches = found.matches.size();
  return found.T_map_query;
}

/// The options of `map_tool merge`.
struct MergeOptions {
  std::string a, b, out;  // map files
  std::string transform;  // T_A_B as X,Y,YAW or X,Y,Z,QX,QY,QZ,QW; empty: searched
  std::string config;     // YAML parameter file; empty: defaults
};

inline int merge(const MergeOptions& options) {
  const std::string &path_a = options.a, &path_b = options.b, &out = options.out;
  const Validated<PipelineConfig> config = load_pipeline_config(config_source(options.config));
  MapStore a = MapStore::load(path_a);
  const MapStore b = MapStore::load(path_b);
  if (a.colour_bins() >= 0 && b.colour_bins() >= 0 && a.colour_bins() != b.colour_bins()) {
    throw std::invalid_argument(path_b + " has " + std::to_string(b.colour_bins()) +
                                " colour bins, " + path_a + " " + std::to_string(a.colour_bins()));
  }
  const std::vector<Landmark> la = a.all(), lb = b.all();
  if (same_landmarks(la, lb)) {
    std::printf("map_tool: %s holds the same landmarks as %s: nothing to merge\n", path_b.c_str(),
                path_a.c_str());
    a.save(out);
    print_line({{"landmarks", a.size()}, {"merged", 0}, {"added", 0}, {"unchanged", a.size()}});
    return 0;
  }
  std::size_t matches = 0;
  const Eigen::Isometry3d T = transform_between(la, lb, options.transform, config, matches);
  const MapMergeResult r =
      merge_maps(a, transformed(lb, T), config.section(&PipelineConfig::decision));
  a.save(out);
  const Eigen::Quaterniond q(T.linear());
  std::printf(
      "map_tool: %zu landmarks of %s merged, %zu taken over, %zu unchanged, %zu added: "
      "%zu landmarks in %s\n",
      r.merged, path_b.c_str(), r.replaced, r.unchanged, r.added, a.size(), out.c_str());
  const Json t = {{"x", T.translation().x()},
                  {"y", T.translation().y()},
                  {"z", T.translation().z()},
                  {"qx", q.x()},
                  {"qy", q.y()},
                  {"qz", q.z()},
                  {"qw", q.w()}};
  print_line({{"landmarks", a.size()},
              {"merged", r.merged},
              {"replaced", r.replaced},
              {"unchanged", r.unchanged},
              {"added", r.added},
              {"search_matches", matches},
              {"T_A_B", t}});
  return 0;
}

}  // namespace signature_slam::cli
