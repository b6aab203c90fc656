// The decision layer (docs/model.md section 6): matches the
// clusters of a frame to stored landmarks or makes them new landmarks.
//
// Per frame:
//  1. Candidates of cluster i: the landmarks whose mean lies within `search_radius` of the
//     cluster's mean, or within the caller's reach for it when that is larger (the pipeline: as
//     far as the filter's gate reaches), fetched by an R*Tree query of the map (never a scan of
//     the whole map).
//  2. For each candidate the divergence vector d (divergence.hpp, observation against landmark;
//     with an offset covariance C, the Gaussian KL is against the landmark's predictive in the
//     map, N(m_l, S_l + C): where the filter is unsure where the landmark lies relative to the
//     robot, a displaced cluster costs less, and W2, a bound in metres, is left out of the gates
//     and the score) and the combined score  s = sum over enabled k of
//     weight_k * d_k / max_k : each divergence in units of its threshold, so s <= sum of enabled
//     weights for every candidate that passes. A pair passes when every enabled d_k <= max_k.
//  3. Matching: passing pairs are taken in increasing score (ties: cluster index, then landmark
//     id); a pair is accepted when neither its cluster nor its landmark is taken. So each cluster
//     gets its best-scoring available candidate and a landmark matches at most one cluster per
//     frame. A cluster whose passing candidates were all taken by other clusters of the frame is
//     *absorbed* by its best one: a second piece of an object already matched (the sampler split
//     it), so it neither changes the landmark nor becomes a new one. A cluster is such a *part*
//     of landmark L when L is among its candidates and either another cluster of the frame took L
//     or the cluster continues a mixture component (the caller's continuation: the sampler
//     carried it over from earlier frames, in which it was associated with L). A part is judged
//     on place and colour: the pair must pass every gate but the angle signature's, which depends
//     on which faces and edges of the object are in sight (`part_angle_gates` false). A second
//     piece, the share w = n_piece / (n_piece + n_taker) of the object in view, is judged as a
//     piece (`piece_bounds`): its place passes when the Gaussian KL gate or the W2 gate does (a
//     far face of a large object lies off the landmark's centre in metres as a half-seen object
//     does), and its colour when KL(Cat_o || Cat_l) <= max(max_categorical_kl, -ln w) (colours
//     among the object's: Cat_l >= w Cat_o bin by bin bounds the KL by -ln w). A continued
//     component is judged as a piece of unknown share (w = 1: the place by either gate, the
//     colour by max_categorical_kl). A part is absorbed by its best such landmark (taken ones
//     first). Any other cluster without a passing pair becomes a new landmark (ids in cluster
//     order), unless (`new_landmark_pieces`, process with the caller's contact test only) it
//     touches a larger such cluster of the frame and passes against it as a second piece does (no
//     offset covariance: both lie in the one frame): the sampler cut an object seen for the first
//     time, and the piece is absorbed by the larger one's new landmark.
//  4. Update of a matched landmark (a decayed merge of sufficient statistics): the landmark counts
//     as w_l = merge_decay * weight points with its moments, the cluster as n_points points with
//     its own; with a = w_l / W, b = n_points / W, W = w_l + n_points:
//        mean = a m_l + b m_o,   cov = a (S_l + e_l e_l^T) + b (S_o + e_o e_o^T), e = m - mean
//        p = a p_l + b p_o,      1 / lambda = a / lambda_l + b / lambda_o  (mean angles merge)
//        weight = W,  observations + 1,  last_seen = max(last_seen, stamp)
//     i.e. the pooled count, mean, scatter, colour and angle sums of both sides. merge_decay < 1
//     bounds the weight by n / (1 - merge_decay), so a landmark keeps following slow change.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/common/types.hpp"
#include "signature_slam/matching/divergence.hpp"
#include "signature_slam/matching/map_store.hpp"

namespace signature_slam {

struct DecisionConfig {
  static constexpr const char* kSection = "decision";

  // m, gate: a landmark whose mean is farther from the cluster mean is never a candidate, unless
  // the caller's reach is farther; wide enough for a partly seen object's drift.
  double search_radius = 0.8;
  // Per-divergence thresholds and their switches (a candidate must pass every enabled one).
  bool use_gaussian_kl = true;  // switch
  // nats, KL(N_o || N_l): a whole object against a half view (BENCHMARKS.md, decision).
  double max_gaussian_kl = 25.0;
  // switch; the KL is against the landmark widened by the offset covariance the caller gives
  // (the pipeline: the filter's innovation covariance of the pair), or against S_l alone.
  bool use_offset_covariance = true;
  // switch; W2 gates only pairs without an offset covariance (the filter's uncertainty judges
  // where a landmark may lie better than a bound in metres that drift outgrows).
  bool use_gaussian_w2 = true;
  double max_gaussian_w2 = 0.5;  // m, W2(N_o, N_l); pose error plus a half-seen object's drift
  // switch, off: the angle rate of a view moves with the view both ways, and this KL's limit is
  // one-sided (the H^2 gate below is symmetric; docs/model.md section 6, step 2).
  bool use_exponential_kl = false;
  // nats; at the limit lambda_l / lambda_o about 3.8, or lambda_o / lambda_l about 11
  double max_exponential_kl = 1.5;
  bool use_exponential_h2 = true;   // switch
  double max_exponential_h2 = 0.4;  // dimensionless in (0, 1]; lambda ratio 9 either way
  bool use_categorical_kl = true;   // switch; ignored for frames without colour
  double max_categorical_kl = 0.5;  // nats, KL(Cat_o || Cat_l)
  // Weights of the combined score (enabled divergences only, each in units of its threshold).
  double weight_gaussian_kl = 1.0;     // dimensionless, >= 0
  double weight_gaussian_w2 = 1.0;     // dimensionless, >= 0
  double weight_exponential_kl = 0.5;  // dimensionless, >= 0
  double weight_exponential_h2 = 0.5;  // dimensionless, >= 0
  double weight_categorical_kl = 1.0;  // dimensionless, >= 0
  // switch; a cluster continuing a mixture component is a part of that component's landmark
  // (step 3 above).
  bool use_continuation = true;
  // switch; parts must pass the angle gates too (true: a continuation adds nothing to step 3).
  bool part_angle_gates = false;
  // switch; a second piece and a continued component pass on place by the Gaussian KL or W2
  // gate, a second piece on colour up to -ln of its share of the object in view (step 3);
  // false: the gates of a part alone.
  bool piece_bounds = true;
  // switch; a cluster may be a piece of a landmark made in the same frame from a larger cluster
  // it touches (step 3).
  bool new_landmark_pieces = true;
  // Signature update of a matched landmark.
  double merge_decay = 0.9;  // dimensionless in (0, 1], factor on the stored weight per match
  // Regularisation of the Gaussian divergences.
  double covariance_floor = kCovarianceFloor;  // m^2, floor on covariance eigenvalues, > 0

  template <class V>
  void visit(V&& v) {
    v("search_radius", search_radius, positive());
    v("use_gaussian_kl", use_gaussian_kl);
    v("max_gaussian_kl", max_gaussian_kl, positive());
    v("use_offset_covariance", use_offset_covariance);
    v("use_gaussian_w2", use_gaussian_w2);
    v("max_gaussian_w2", max_gaussian_w2, positive());
    v("use_exponential_kl", use_exponential_kl);
    v("max_exponential_kl", max_exponential_kl, positive());
    v("use_exponential_h2", use_exponential_h2);
    v("max_exponential_h2", max_exponential_h2, greater_than(0.0) && at_most(1.0));
    v("use_categorical_kl", use_categorical_kl);
    v("max_categorical_kl", max_categorical_kl, positive());
    v("weight_gaussian_kl", weight_gaussian_kl, non_negative());
    v("weight_gaussian_w2", weight_gaussian_w2, non_negative());
    v("weight_exponential_kl", weight_exponential_kl, non_negative());
    v("weight_exponential_h2", weight_exponential_h2, non_negative());
    v("weight_categorical_kl", weight_categorical_kl, non_negative());
    v("use_continuation", use_continuation);
    v("part_angle_gates", part_angle_gates);
    v("piece_bounds", piece_bounds);
    v("new_landmark_pieces", new_landmark_pieces);
    v("merge_decay", merge_decay, greater_than(0.0) && at_most(1.0));
    v("covariance_floor", covariance_floor, positive());
  }
};

/// The decision for one cluster of a frame, in the order of the input clusters.
struct ClusterDecision {
  std::uint64_t landmark_id = 0;  // the matched landmark, or the new one made from the cluster
  bool is_new = false;            // true: no candidate passed; a landmark was created
  // The divergences and score against `compared_id`: the matched landmark, or for a new landmark
  // the lowest-score landmark within the radius that was rejected (0 and zeros: there was none).
  DivergenceVector divergences;
  double score = 0.0;  // dimensionless, combined score (see above)
  std::uint64_t compared_id = 0;
  std::size_t candidates = 0;  // landmarks within the search radius
  // true: a part (step 3 above) of a landmark another cluster of the frame took, or (`continued`)
  // of the landmark of the mixture component it continues; `landmark_id` is that landmark, left
  // unchanged, and the cluster is no measurement for the filter.
  bool absorbed = false;
  bool continued = false;  // absorbed as the continuation of a component (see above)
};

/// The covariance (m^2, map frame) of the offset between a cluster's mean (by index into the
/// frame's clusters) and a candidate landmark's mean that the pose and position uncertainty
/// explain. An empty function: none (the landmark's shape S_l alone).
using OffsetCovariance = std::function<Eigen::Matrix3d(std::size_t cluster, const Landmark&)>;
/// How far (m) from cluster i's mean its candidates are looked for at least: the pipeline gives
/// the reach of the filter's gate along the largest axis of its uncertainty of where the cluster
/// lies; the candidates are the landmarks within the larger of that and `search_radius`.
using CandidateReach = std::function<double(std::size_t cluster)>;
/// The landmark that the mixture component of cluster i (ClusterSummary::id, which the sampler
/// keeps while the component lives) was associated with in earlier frames, or 0 for none.
using Continuation = std::function<std::uint64_t(std::size_t cluster)>;
/// Whether clusters i and j of the frame touch (no gap of the frame's resolution between them).
/// An empty function: no cluster is a piece of a landmark made in the same frame.
using Touching = std::function<bool(std::size_t i, std::size_t j)>;

class DecisionLayer {
 public:
  /// A plain config is checked here (ConfigError naming the key); the map must outlive the layer.
  DecisionLayer(Validated<DecisionConfig> config, MapStore& map);

  /// Matches the clusters of one frame (stamp in ns), updates matched landmarks and adds new
  /// ones. Throws std::invalid_argument naming the cluster when one is not a valid signature
  /// (n_points 0, non-finite values, covariance not PSD, probabilities not summing to 1,
  /// lambda <= 0, or colour bins differing from the map's); the map is then left unchanged.
  std::vector<ClusterDecision> process(const std::vector<ClusterSummary>& clusters, StampNs stamp,
                                       const OffsetCovariance& offset = {},
                                       const CandidateReach& reach = {},
                                       const Continuation& continuation = {},
                                       const Touching& touching = {});

  /// Steps 1-3 alone, the map left unchanged (localisation-only use): each cluster is matched,
  /// absorbed, or unmatched (`is_new` true with `landmark_id` 0: no landmark was made). The
  /// decisions of `process` for the same map and clusters, but for the ids of new landmarks and
  /// for pieces of them (no landmark is made, so none takes a piece). Throws as `process` does.
  std::vector<ClusterDecision> match(const std::vector<ClusterSummary>& clusters,
                                     const OffsetCovariance& offset = {},
                                     const CandidateReach& reach = {},
                                     const Continuation& continuation = {}) const;

  const DecisionConfig& config() const { return config_; }

 private:
  DecisionConfig config_;
  MapStore& map_;
};

/// The combined score of step 2 under `config`: sum over enabled k of weight_k d_k / max_k.
double decision_score(const DecisionConfig& config, const DivergenceVector& d);
/// Whether `d` passes every enabled threshold of `config`.
bool decision_passes(const DecisionConfig& config, const DivergenceVector& d);

/// The landmark a cluster would become (weight n_points, one observation, seen at `stamp`).
Landmark landmark_from_cluster(const ClusterSummary& cluster, StampNs stamp);

/// The decayed merge of step 4 above: `landmark` updated with `cluster` seen at `stamp`.
Landmark merge_observation(const Landmark& landmark, const ClusterSummary& cluster, StampNs stamp,
                           double merge_decay);

}  // namespace signature_slam
