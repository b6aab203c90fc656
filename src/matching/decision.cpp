// The decision layer: candidates from the map's R*Tree, divergence gating, greedy one-to-one
// matching by score, merge or creation (decision.hpp; docs/model.md section 6).
#include "signature_slam/matching/decision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace signature_slam {

DecisionLayer::DecisionLayer(Validated<DecisionConfig> config, MapStore& map)
    : config_(*config), map_(map) {}

double decision_score(const DecisionConfig& c, const DivergenceVector& d) {
  double s = 0.0;
  if (c.use_gaussian_kl) s += c.weight_gaussian_kl * d.gaussian_kl / c.max_gaussian_kl;
  if (c.use_gaussian_w2) s += c.weight_gaussian_w2 * d.gaussian_w2 / c.max_gaussian_w2;
  if (c.use_exponential_kl) s += c.weight_exponential_kl * d.exponential_kl / c.max_exponential_kl;
  if (c.use_exponential_h2) s += c.weight_exponential_h2 * d.exponential_h2 / c.max_exponential_h2;
  if (c.use_categorical_kl) s += c.weight_categorical_kl * d.categorical_kl / c.max_categorical_kl;
  return s;
}

bool decision_passes(const DecisionConfig& c, const DivergenceVector& d) {
  return (!c.use_gaussian_kl || d.gaussian_kl <= c.max_gaussian_kl) &&
         (!c.use_gaussian_w2 || d.gaussian_w2 <= c.max_gaussian_w2) &&
         (!c.use_exponential_kl || d.exponential_kl <= c.max_exponential_kl) &&
         (!c.use_exponential_h2 || d.exponential_h2 <= c.max_exponential_h2) &&
         (!c.use_categorical_kl || d.categorical_kl <= c.max_categorical_kl);
}

namespace {

struct Pair {
  DivergenceVector divergences;
  double score;
  std::size_t cluster;
  std::size_t candidate;  // index into that cluster's candidate list
  bool passes;            // every enabled gate
};

void check_cluster(const ClusterSummary& c, std::size_t i, int colour_bins) {
  const std::string where = "cluster " + std::to_string(i) + ": ";
  if (c.n_points == 0) throw std::invalid_argument(where + "n_points is 0");
  const std::string problem = landmark_problem(landmark_from_cluster(c, 0));
  if (!problem.empty()) throw std::invalid_argument(where + problem);
  if (colour_bins >= 0 && c.colour_probs.size() != colour_bins) {
    throw std::invalid_argument(where + std::to_string(c.colour_probs.size()) +
                                " colour bins, the map has " + std::to_string(colour_bins));
  }
}

SignatureView view_of(const ClusterSummary& c) {
  return {c.mu, c.sigma, c.colour_probs, c.lambda};
}

// The gates of a pair whose KL is against the landmark's predictive: the location is judged
// against the filter's uncertainty there (and by the filter's own gate after), so W2's bound in
// metres, which the drift before a loop closes outgrows, is left out of the gates and the score.
DecisionConfig predictive_gates(DecisionConfig c) {
  c.use_gaussian_w2 = false;
  return c;
}

// The gates of a part of an object (a second piece, or a component continued) against the
// object's landmark: the place and the colour, not the angle signature, which depends on the part
// of the object in sight (decision.hpp, step 3).
DecisionConfig part_gates(DecisionConfig c) {
  c.use_exponential_kl = c.use_exponential_kl && c.part_angle_gates;
  c.use_exponential_h2 = c.use_exponential_h2 && c.part_angle_gates;
  return c;
}

// Whether the Gaussian KL of a pair is against the landmark's predictive (step 2).
bool widened(const DecisionConfig& c, const OffsetCovariance& offset) {
  return c.use_offset_covariance && static_cast<bool>(offset);
}

DecisionConfig pair_gates(const DecisionConfig& c, const OffsetCovariance& offset) {
  return widened(c, offset) ? predictive_gates(c) : c;
}

// Steps 1-2 for cluster i: its candidates (landmark means within `radius`), the lowest-score
// pair reported for it, and every pair with whether it passes every enabled threshold.
std::vector<Landmark> evaluate(const DecisionLayer& layer, const MapStore& map,
                               const ClusterSummary& c, std::size_t i, double radius,
                               const OffsetCovariance& offset, ClusterDecision& out,
                               std::vector<Pair>& pairs) {
  const DecisionConfig& cfg = layer.config();
  const DecisionConfig gates = pair_gates(cfg, offset);
  std::vector<Landmark> near = map.query_box(c.mu, radius);
  near.erase(std::remove_if(near.begin(), near.end(),
                            [&](const Landmark& lm) {
                              return (lm.mean.cast<double>() - c.mu).norm() > radius;
                            }),
             near.end());
  out.candidates = near.size();
  for (std::size_t k = 0; k < near.size(); ++k) {
    DivergenceVector d = divergences(view_of(c), near[k].view(), cfg.covariance_floor);
    if (widened(cfg, offset)) {
      const Eigen::Matrix3d predictive = near[k].view().covariance + offset(i, near[k]);
      d.gaussian_kl =
          gaussian_kl(c.mu, c.sigma, near[k].mean.cast<double>(), predictive, cfg.covariance_floor);
    }
    const double s = decision_score(gates, d);
    if (k == 0 || s < out.score) out = {0, true, d, s, near[k].id, near.size()};
    pairs.push_back({d, s, i, k, decision_passes(gates, d)});
  }
  return near;
}

// A landmark taken in step 3 and the cluster that took it.
struct Take {
  std::uint64_t landmark;
  std::size_t cluster;
};

const Take* find_take(const std::vector<Take>& takes, std::uint64_t landmark) {
  const auto t = std::find_if(takes.begin(), takes.end(),
                              [&](const Take& x) { return x.landmark == landmark; });
  return t == takes.end() ? nullptr : &*t;
}

// A piece's share of the object that it and `whole` are pieces of, by points.
double share(const ClusterSummary& piece, const ClusterSummary& whole) {
  const double n = static_cast<double>(piece.n_points);
  return n / (n + static_cast<double>(whole.n_points));
}

// Whether divergences `d` of a second piece, the share `w` of its object in view, pass `gates`
// (those of a part) as a piece does (decision.hpp, step 3): the place by the Gaussian KL gate or
// the W2 gate, the colour up to max(max_categorical_kl, -ln w).
bool piece_passes(const DecisionConfig& config, DecisionConfig gates, const DivergenceVector& d,
                  double w) {
  if (config.piece_bounds) {
    if (config.use_gaussian_w2 && d.gaussian_w2 <= config.max_gaussian_w2) {
      gates.use_gaussian_kl = false;
      gates.use_gaussian_w2 = false;
    }
    gates.max_categorical_kl = std::max(gates.max_categorical_kl, -std::log(w));
  }
  return decision_passes(gates, d);
}

// The lowest-score pair of cluster i (pairs sorted by score) that `accepts`; nullptr if none.
template <class Accepts>
const Pair* part_pair(std::size_t i, const std::vector<Pair>& pairs, Accepts&& accepts) {
  for (const Pair& p : pairs) {
    if (p.cluster == i && accepts(p)) return &p;
  }
  return nullptr;
}

struct Part {
  const Pair* pair;  // nullptr: the cluster is no part of a landmark
  bool continued;    // the landmark is that of the component the cluster continues
};

// What step 3 knows of a frame when it looks for parts.
struct FrameParts {
  const DecisionConfig& config;
  DecisionConfig gates;  // those of a part
  const std::vector<ClusterSummary>& clusters;
  const std::vector<std::vector<Landmark>>& candidates;
  const std::vector<Pair>& pairs;
  const std::vector<Take>& takes;
};

// Cluster i, without a passing pair to a landmark left free, as a part (step 3): its best pair
// with a landmark another cluster of the frame took, judged as a second piece, or else its best
// pair with the landmark of the component it continues (`continued`, 0: none), judged as a piece
// whose share of the object is unknown (w = 1: the colour gate unwidened).
Part part_of(const FrameParts& f, std::size_t i, std::uint64_t continued) {
  const std::vector<Landmark>& near = f.candidates[i];
  const auto as_piece = [&](const Pair& p) {
    const Take* t = find_take(f.takes, near[p.candidate].id);
    if (t == nullptr) return false;
    return piece_passes(f.config, f.gates, p.divergences,
                        share(f.clusters[i], f.clusters[t->cluster]));
  };
  if (const Pair* p = part_pair(i, f.pairs, as_piece)) return {p, false};
  if (continued == 0) return {nullptr, false};
  const auto as_continued = [&](const Pair& p) {
    return near[p.candidate].id == continued && piece_passes(f.config, f.gates, p.divergences, 1.0);
  };
  return {part_pair(i, f.pairs, as_continued), true};
}

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

// Step 3, last: the clusters left new, largest first. Each is a piece of the landmark that a
// larger one of them becomes when it touches that one and passes against it as a second piece
// does (the lowest score of those within the search radius); else it becomes a landmark itself.
// Per cluster: the index of the cluster whose landmark takes it as a piece, or kNone. A piece's
// decision gets its divergences and score against that cluster.
std::vector<std::size_t> pieces_of_new(const DecisionConfig& config,
                                       const std::vector<ClusterSummary>& clusters,
                                       const Touching& touching,
                                       std::vector<ClusterDecision>& out) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    if (out[i].is_new) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return clusters[a].n_points > clusters[b].n_points;
  });
  std::vector<std::size_t> maker(clusters.size(), kNone);
  std::vector<std::size_t> made;
  const DecisionConfig gates = part_gates(config);
  for (const std::size_t i : order) {
    for (const std::size_t j : made) {
      if ((clusters[j].mu - clusters[i].mu).norm() > config.search_radius) continue;
      const DivergenceVector d =
          divergences(view_of(clusters[i]), view_of(clusters[j]), config.covariance_floor);
      const double s = decision_score(gates, d);
      if ((maker[i] != kNone && s >= out[i].score) ||
          !piece_passes(config, gates, d, share(clusters[i], clusters[j])) || !touching(i, j)) {
        continue;
      }
      maker[i] = j;
      out[i].divergences = d;
      out[i].score = s;
    }
    if (maker[i] == kNone) made.push_back(i);
  }
  return maker;
}

}  // namespace

std::vector<ClusterDecision> DecisionLayer::match(const std::vector<ClusterSummary>& clusters,
                                                  const OffsetCovariance& offset,
                                                  const CandidateReach& reach,
                                                  const Continuation& continuation) const {
  int colour_bins = map_.colour_bins();
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    check_cluster(clusters[i], i, colour_bins);
    colour_bins = static_cast<int>(clusters[i].colour_probs.size());
  }
  std::vector<ClusterDecision> out(clusters.size());
  std::vector<std::vector<Landmark>> candidates(clusters.size());
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    const double radius = std::max(config_.search_radius, reach ? reach(i) : 0.0);
    candidates[i] = evaluate(*this, map_, clusters[i], i, radius, offset, out[i], pairs);
  }
  // Step 3: pairs by increasing score; ties by cluster index, then landmark id.
  std::sort(pairs.begin(), pairs.end(), [&](const Pair& x, const Pair& y) {
    if (x.score != y.score) return x.score < y.score;
    if (x.cluster != y.cluster) return x.cluster < y.cluster;
    return candidates[x.cluster][x.candidate].id < candidates[y.cluster][y.candidate].id;
  });
  std::vector<bool> cluster_taken(clusters.size(), false);
  std::vector<Take> takes;
  std::vector<const Pair*> absorbing(clusters.size(), nullptr);  // best pair to a taken landmark
  for (const Pair& p : pairs) {
    const Landmark& lm = candidates[p.cluster][p.candidate];
    if (!p.passes || cluster_taken[p.cluster]) continue;
    if (find_take(takes, lm.id) != nullptr) {
      if (absorbing[p.cluster] == nullptr) absorbing[p.cluster] = &p;
      continue;
    }
    cluster_taken[p.cluster] = true;
    takes.push_back({lm.id, p.cluster});
    out[p.cluster] = {lm.id, false, p.divergences, p.score, lm.id, candidates[p.cluster].size()};
  }
  const FrameParts frame{
      config_, part_gates(pair_gates(config_, offset)), clusters, candidates, pairs, takes};
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    if (cluster_taken[i]) continue;
    const Part part =
        absorbing[i] != nullptr
            ? Part{absorbing[i], false}
            : part_of(frame, i, config_.use_continuation && continuation ? continuation(i) : 0);
    if (part.pair == nullptr) {
      out[i].is_new = true;
      continue;
    }
    const std::uint64_t id = candidates[i][part.pair->candidate].id;
    out[i] = {
        id,   false,         part.pair->divergences, part.pair->score, id, candidates[i].size(),
        true, part.continued};
  }
  return out;
}

std::vector<ClusterDecision> DecisionLayer::process(const std::vector<ClusterSummary>& clusters,
                                                    StampNs stamp, const OffsetCovariance& offset,
                                                    const CandidateReach& reach,
                                                    const Continuation& continuation,
                                                    const Touching& touching) {
  std::vector<ClusterDecision> out = match(clusters, offset, reach, continuation);
  const std::vector<std::size_t> maker = config_.new_landmark_pieces && touching
                                             ? pieces_of_new(config_, clusters, touching, out)
                                             : std::vector<std::size_t>(clusters.size(), kNone);
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    ClusterDecision& d = out[i];
    if (d.is_new && maker[i] == kNone) {
      d.landmark_id = map_.add(landmark_from_cluster(clusters[i], stamp));
    } else if (!d.is_new && !d.absorbed) {  // step 4
      map_.update(
          merge_observation(map_.get(d.landmark_id), clusters[i], stamp, config_.merge_decay));
    }
  }
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    if (maker[i] == kNone) continue;
    const std::uint64_t id = out[maker[i]].landmark_id;
    out[i] = {id, false, out[i].divergences, out[i].score, id, out[i].candidates, true, false};
  }
  return out;
}

}  // namespace signature_slam
