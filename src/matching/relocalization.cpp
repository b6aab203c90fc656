// Global relocalisation: signature candidates, hypotheses from consistent pairs or triples, the
// decision layer's test under each hypothesis, and acceptance (relocalization.hpp).
#include "signature_slam/matching/relocalization.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

#include "matching/relocalization_fit.hpp"

namespace signature_slam {

namespace {

using relocalization::PointPair;

struct Candidate {
  std::size_t query;
  std::size_t map;
  double score;
};

struct Hypothesis {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::vector<std::pair<std::size_t, std::size_t>> matches;  // (query, map) indices
  double score = 0.0;                                        // sum over the matches
};

bool better(const Hypothesis& a, const Hypothesis& b) {
  if (a.matches.size() != b.matches.size()) return a.matches.size() > b.matches.size();
  return a.score < b.score;
}

// Map landmarks by cell of a grid of edge `cell` (the decision layer's search radius), so that
// the landmarks near a point are those of the 27 cells around it.
class Grid {
 public:
  Grid(const std::vector<Landmark>& map, double cell) : cell_(cell) {
    for (std::size_t i = 0; i < map.size(); ++i)
      cells_[key(map[i].mean.cast<double>())].push_back(i);
  }
  template <class F>
  void near(const Eigen::Vector3d& p, F&& f) const {
    const Eigen::Vector3d c = (p / cell_).array().floor();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(c + Eigen::Vector3d(dx, dy, dz), false));
          if (it == cells_.end()) continue;
          for (const std::size_t i : it->second) f(i);
        }
  }

 private:
  std::int64_t key(const Eigen::Vector3d& p, bool scale = true) const {
    const Eigen::Vector3d c = scale ? Eigen::Vector3d((p / cell_).array().floor()) : p;
    const auto axis = [](double v) {
      return (static_cast<std::int64_t>(v) + (1 << 20)) & 0x1FFFFF;
    };
    return (axis(c.x()) << 42) | (axis(c.y()) << 21) | axis(c.z());
  }
  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

class Search {
 public:
  Search(const RelocalizationConfig& config, const DecisionConfig& decision, PoseModel model,
         const std::vector<QueryLandmark>& query, const std::vector<Landmark>& map,
         double map_variance)
      : config_(config),
        decision_(decision),
        model_(model),
        query_(query),
        map_(map),
        map_variance_(map_variance),
        grid_(map, decision.search_radius) {}

  // Step 1: the best signature candidates of each query landmark.
  std::vector<Candidate> candidates() const {
    std::vector<Candidate> out;
    const bool planar = model_ == PoseModel::kPlanar;
    for (std::size_t q = 0; q < query_.size(); ++q) {
      std::vector<Candidate> own;
      for (std::size_t m = 0; m < map_.size(); ++m) {
        const DivergenceVector d = signature_divergences(query_[q].landmark.view(), map_[m].view(),
                                                         planar, decision_.covariance_floor);
        if (decision_passes(decision_, d)) own.push_back({q, m, decision_score(decision_, d)});
      }
      std::sort(own.begin(), own.end(), [](const Candidate& a, const Candidate& b) {
        return a.score != b.score ? a.score < b.score : a.map < b.map;
      });
      own.resize(std::min<std::size_t>(own.size(), config_.candidates_per_landmark));
      out.insert(out.end(), own.begin(), own.end());
    }
    return out;
  }

  // Step 3: the query landmarks moved by T and matched one-to-one with the map landmarks near
  // them that pass the decision layer's gates, by increasing score; then the transform refitted
  // to the matches and the matching repeated.
  Hypothesis evaluate(const Eigen::Isometry3d& T0) const {
    Hypothesis h = match(T0);
    for (int refit = 0; refit < 2 && h.matches.size() >= min_pairs(); ++refit) {
      Hypothesis next = match(relocalization::fit(model_, pairs(h)));
      if (better(h, next)) break;  // the refit lost matches: keep the first
      const bool same = next.matches == h.matches;
      h = std::move(next);
      if (same) break;
    }
    return h;
  }

  // A cheap bound before `evaluate`: the candidates that T brings within the largest distance a
  // passing pair can have (W2 is at least the distance between the means).
  bool promising(const Eigen::Isometry3d& T, const std::vector<Candidate>& c) const {
    double reach = decision_.search_radius;
    if (decision_.use_gaussian_w2) reach = std::min(reach, decision_.max_gaussian_w2);
    std::size_t near = 0;
    for (const Candidate& x : c) {
      const Eigen::Vector3d moved = T * query_[x.query].landmark.mean.cast<double>();
      if ((moved - map_[x.map].mean.cast<double>()).norm() <= reach) ++near;
    }
    return near >= static_cast<std::size_t>(config_.min_matches);
  }

  // The matches of h with the noise of both positions and the query landmark's own drift.
  std::vector<PointPair> pairs(const Hypothesis& h) const {
    std::vector<PointPair> out;
    const Eigen::Matrix3d R = h.T.linear();
    for (const auto& [q, m] : h.matches) {
      const QueryLandmark& ql = query_[q];
      const Eigen::Vector3d p = ql.landmark.mean.cast<double>();
      const Eigen::Matrix3d C =
          ql.position_covariance + relocalization::drift_covariance(model_, ql.drift, p, p);
      out.push_back({p, map_[m].mean.cast<double>(),
                     R * C * R.transpose() + map_variance_ * Eigen::Matrix3d::Identity(), ql.drift,
                     ql.landmark.last_seen});
    }
    return out;
  }

  std::size_t min_pairs() const { return model_ == PoseModel::kPlanar ? 2 : 3; }

  // The largest distance between the places two transforms give a query landmark.
  double separation(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) const {
    double out = 0.0;
    for (const QueryLandmark& q : query_) {
      const Eigen::Vector3d p = q.landmark.mean.cast<double>();
      out = std::max(out, (a * p - b * p).norm());
    }
    return out;
  }

 private:
  Hypothesis match(const Eigen::Isometry3d& T) const {
    struct Pair {
      double score;
      std::size_t query, map;
    };
    std::vector<Pair> passing;
    const Eigen::Matrix3d R = T.linear();
    const double radius2 = decision_.search_radius * decision_.search_radius;
    for (std::size_t q = 0; q < query_.size(); ++q) {
      SignatureView moved = query_[q].landmark.view();
      moved.mean = T * moved.mean;
      moved.covariance = R * moved.covariance * R.transpose();
      grid_.near(moved.mean, [&](std::size_t m) {
        if ((map_[m].mean.cast<double>() - moved.mean).squaredNorm() > radius2) return;
        const DivergenceVector d = divergences(moved, map_[m].view(), decision_.covariance_floor);
        if (decision_passes(decision_, d)) passing.push_back({decision_score(decision_, d), q, m});
      });
    }
    std::sort(passing.begin(), passing.end(), [](const Pair& a, const Pair& b) {
      if (a.score != b.score) return a.score < b.score;
      return a.query != b.query ? a.query < b.query : a.map < b.map;
    });
    Hypothesis h;
    h.T = T;
    std::vector<bool> query_taken(query_.size(), false), map_taken(map_.size(), false);
    for (const Pair& p : passing) {
      if (query_taken[p.query] || map_taken[p.map]) continue;
      query_taken[p.query] = map_taken[p.map] = true;
      h.matches.emplace_back(p.query, p.map);
      h.score += p.score;
    }
    std::sort(h.matches.begin(), h.matches.end());
    return h;
  }

  const RelocalizationConfig& config_;
  const DecisionConfig& decision_;
  PoseModel model_;
  const std::vector<QueryLandmark>& query_;
  const std::vector<Landmark>& map_;
  double map_variance_;
  Grid grid_;
};

// Two candidates can belong to one transform: other query and map landmarks at distances that
// agree, and far enough apart to fix a rotation.
bool consistent(const Candidate& a, const Candidate& b, const std::vector<QueryLandmark>& query,
                const std::vector<Landmark>& map, bool planar, double tolerance) {
  if (a.query == b.query || a.map == b.map) return false;
  Eigen::Vector3d dq = (query[a.query].landmark.mean - query[b.query].landmark.mean).cast<double>();
  Eigen::Vector3d dm = (map[a.map].mean - map[b.map].mean).cast<double>();
  if (planar) {
    dq.z() = 0.0;
    dm.z() = 0.0;
  }
  return dq.norm() >= 2.0 * tolerance && std::abs(dq.norm() - dm.norm()) <= tolerance;
}

std::uint64_t pair_key(std::size_t a, std::size_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

// Step 2: every consistent pair (planar) or triple (6dof) of candidates, skipping those whose
// candidates a hypothesis already evaluated matched together (they would give it again).
std::vector<Hypothesis> hypotheses(const Search& search, const std::vector<Candidate>& c,
                                   const std::vector<QueryLandmark>& query,
                                   const std::vector<Landmark>& map, PoseModel model,
                                   double tolerance) {
  const bool planar = model == PoseModel::kPlanar;
  std::set<std::uint64_t> covered;  // candidate index pairs matched by one hypothesis
  std::vector<Hypothesis> out;
  const auto index_of = [&](std::size_t q, std::size_t m) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < c.size(); ++i)
      if (c[i].query == q && c[i].map == m) return i;
    return std::nullopt;
  };
  const auto record = [&](Hypothesis h) {
    std::vector<std::size_t> used;
    for (const auto& [q, m] : h.matches)
      if (const auto i = index_of(q, m)) used.push_back(*i);
    for (std::size_t x = 0; x < used.size(); ++x)
      for (std::size_t y = x + 1; y < used.size(); ++y) covered.insert(pair_key(used[x], used[y]));
    out.push_back(std::move(h));
  };
  const auto q = [&](std::size_t i) { return query[c[i].query].landmark.mean.cast<double>(); };
  const auto m = [&](std::size_t i) { return map[c[i].map].mean.cast<double>(); };
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (std::size_t j = i + 1; j < c.size(); ++j) {
      if (!consistent(c[i], c[j], query, map, planar, tolerance)) continue;
      if (planar) {
        if (covered.count(pair_key(i, j)) > 0) continue;
        const Eigen::Isometry3d T = relocalization::planar_from_two(q(i), q(j), m(i), m(j));
        if (search.promising(T, c)) record(search.evaluate(T));
        continue;
      }
      for (std::size_t k = j + 1; k < c.size(); ++k) {
        if (!consistent(c[i], c[k], query, map, false, tolerance) ||
            !consistent(c[j], c[k], query, map, false, tolerance)) {
          continue;
        }
        if (covered.count(pair_key(i, j)) && covered.count(pair_key(i, k)) &&
            covered.count(pair_key(j, k))) {
          continue;
        }
        const Eigen::Vector3d n = (q(j) - q(i)).cross(q(k) - q(i));
        if (n.norm() < tolerance * tolerance) continue;  // nearly collinear: no rotation
        const std::vector<PointPair> three = {{q(i), m(i), Eigen::Matrix3d::Identity()},
                                              {q(j), m(j), Eigen::Matrix3d::Identity()},
                                              {q(k), m(k), Eigen::Matrix3d::Identity()}};
        const Eigen::Isometry3d T = relocalization::fit(model, three);
        if (search.promising(T, c)) record(search.evaluate(T));
      }
    }
  }
  return out;
}

}  // namespace

OdometryDrift OdometryDrift::since(const OdometryDrift& earlier) const {
  return {translation - earlier.translation, rotation - earlier.rotation,
          rotation_at - earlier.rotation_at, rotation_at2 - earlier.rotation_at2};
}

void OdometryDrift::add(double translation_variance, double rotation_variance,
                        const Eigen::Vector3d& at) {
  translation += translation_variance;
  rotation += rotation_variance;
  rotation_at += rotation_variance * at;
  rotation_at2 += rotation_variance * at * at.transpose();
}

Relocalizer::Relocalizer(const Validated<RelocalizationConfig>& config,
                         const Validated<DecisionConfig>& decision, PoseModel model)
    : config_(*config), decision_(*decision), model_(model) {}

RelocalizationResult Relocalizer::search(const std::vector<QueryLandmark>& query,
                                         const std::vector<Landmark>& map,
                                         double map_position_variance,
                                         const std::optional<Eigen::Vector3d>& reference) const {
  RelocalizationResult result;
  result.query = query.size();
  if (map.empty()) {
    result.message = "the map is empty: nothing to match";
    return result;
  }
  const auto need = static_cast<std::size_t>(config_.min_matches);
  if (query.size() < need) {
    result.message =
        std::to_string(query.size()) + " landmarks in view, " + std::to_string(need) + " needed";
    return result;
  }
  const Search search(config_, decision_, model_, query, map, map_position_variance);
  const std::vector<Candidate> candidates = search.candidates();
  result.candidates = candidates.size();
  const std::vector<Hypothesis> all =
      hypotheses(search, candidates, query, map, model_, config_.distance_tolerance);
  result.hypotheses = all.size();
  const auto best = std::min_element(all.begin(), all.end(), better);
  if (best == all.end() || best->matches.size() < need) {
    result.message = "no transform explains " + std::to_string(need) + " matches (best: " +
                     std::to_string(best == all.end() ? 0 : best->matches.size()) + ")";
    return result;
  }
  for (const Hypothesis& h : all) {
    if (h.matches.size() >= need && search.separation(h.T, best->T) > config_.distinct_distance) {
      result.rival_matches = std::max(result.rival_matches, h.matches.size());
    }
  }
  std::ostringstream text;
  text << best->matches.size() << " of " << query.size() << " landmarks matched";
  if (static_cast<double>(best->matches.size()) <
      config_.min_match_share * static_cast<double>(query.size())) {
    result.message = text.str() + ": too few";
    return result;
  }
  if (result.rival_matches + static_cast<std::size_t>(config_.ambiguity_margin) >
      best->matches.size()) {
    result.message = text.str() + ", ambiguous: another transform matches " +
                     std::to_string(result.rival_matches);
    return result;
  }
  const std::optional<relocalization::PoseFit> fit =
      relocalization::refine(model_, best->T, search.pairs(*best));
  if (!fit) {
    result.message = text.str() + ", but they do not fix the pose (collinear)";
    return result;
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& [q, m] : best->matches) centroid += query[q].landmark.mean.cast<double>();
  centroid /= static_cast<double>(best->matches.size());
  const auto [position_std, heading_std] =
      relocalization::pose_std(model_, fit->T * reference.value_or(centroid), fit->covariance);
  result.position_std = position_std;
  result.heading_std = heading_std;
  char precision[96];
  std::snprintf(precision, sizeof precision, " (std %.3f m, %.2f deg)", position_std,
                heading_std * 180.0 / M_PI);
  text << precision;
  result.message = text.str();
  if (position_std > config_.max_position_std || heading_std > config_.max_heading_std) {
    result.message += ": not precise enough";
    return result;
  }
  result.found = true;
  result.T_map_query = fit->T;
  result.covariance = fit->covariance;
  for (const auto& [q, m] : best->matches) {
    result.matches.emplace_back(query[q].landmark.id, map[m].id);
  }
  return result;
}

}  // namespace signature_slam
