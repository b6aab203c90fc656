// The decision layer on constructed signatures: the cases of docs/model.md section 6 (the
// thesis's Figure 14, see section 10: a new colour at the same place, an object moved beyond the
// gate), one-to-one matching by score, candidates from the spatial index, the decayed merge
// against a batch computation, sessions across a save and load, config checks and bad clusters.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "common/config_values.hpp"
#include "common/random_landmarks.hpp"
#include "common/test_data.hpp"
#include "signature_slam/common/yaml_params.hpp"
#include "signature_slam/matching/decision.hpp"

namespace signature_slam {
namespace {

constexpr int kBins = 10;

// A cluster of `n` points around `mu` with isotropic spread `sd` (m), colour mostly in bin `peak`.
ClusterSummary cluster(const Eigen::Vector3d& mu, int peak, double sd = 0.05, double lambda = 2.0,
                       std::size_t n = 100) {
  ClusterSummary c;
  c.n_points = n;
  c.mu = mu;
  c.sigma = Eigen::Matrix3d::Identity() * sd * sd;
  c.colour_probs = Eigen::VectorXd::Constant(kBins, 0.02);
  c.colour_probs[peak] = 1.0 - 0.02 * (kBins - 1);
  c.lambda = lambda;
  return c;
}

const Eigen::Vector3d kPlace(1.0, 0.5, 0.8);
constexpr int kYellow = 2;
constexpr int kBlue = 7;

TEST(Decision, SamePlaceDifferentColourBecomesNewLandmark) {
  // docs/model.md section 6 (thesis Figure 14, pictures 1-2): a yellow folder replaced by a blue
  // trash can of about the same size.
  MapStore map;
  DecisionLayer layer(DecisionConfig{}, map);
  const auto first = layer.process({cluster(kPlace, kYellow)}, 100);
  ASSERT_TRUE(first[0].is_new);
  const auto again = layer.process({cluster(kPlace + Eigen::Vector3d(0.01, 0, 0), kYellow)}, 200);
  EXPECT_FALSE(again[0].is_new);
  EXPECT_EQ(again[0].landmark_id, first[0].landmark_id);
  const auto swapped = layer.process({cluster(kPlace, kBlue)}, 300);
  EXPECT_TRUE(swapped[0].is_new);
  EXPECT_NE(swapped[0].landmark_id, first[0].landmark_id);
  EXPECT_EQ(swapped[0].compared_id, first[0].landmark_id);
  // It failed on colour alone: KL(Cat_blue || Cat_yellow) = 0.82 ln(0.82/0.02) + 0.02 ln(0.02/0.82)
  // = 3.0451 - 0.0743 = 2.9708 nats > 0.5, while the Gaussian parts stay small.
  EXPECT_NEAR(swapped[0].divergences.categorical_kl, 2.9708, 1e-3);
  EXPECT_LT(swapped[0].divergences.gaussian_w2, DecisionConfig{}.max_gaussian_w2);
  EXPECT_EQ(map.size(), 2u);
}

TEST(Decision, ObjectMovedBeyondTheGateBecomesNewLandmark) {
  // docs/model.md section 6 (thesis Figure 14, pictures 3-4): the same folder moved. Within the
  // gate and the W2 threshold it is the same landmark; 1 m away (gate 0.8 m) no landmark is even a
  // candidate.
  MapStore map;
  DecisionLayer layer(DecisionConfig{}, map);
  const std::uint64_t id = layer.process({cluster(kPlace, kYellow)}, 1)[0].landmark_id;
  // Moved 0.6 m: inside the gate, but W2 = 0.6 m (same shape) exceeds max_gaussian_w2 = 0.5 m
  // (and KL = 1/2 0.6^2 / 0.05^2 = 72 nats exceeds max_gaussian_kl = 20).
  const auto shifted = layer.process({cluster(kPlace + Eigen::Vector3d(0, 0, -0.6), kYellow)}, 2);
  EXPECT_TRUE(shifted[0].is_new);
  EXPECT_EQ(shifted[0].candidates, 1u);
  EXPECT_NEAR(shifted[0].divergences.gaussian_w2, 0.6, 1e-6);
  EXPECT_NEAR(shifted[0].divergences.gaussian_kl, 72.0, 1e-3);
  const auto near = layer.process({cluster(kPlace + Eigen::Vector3d(0, 0.02, 0), kYellow)}, 3);
  EXPECT_EQ(near[0].landmark_id, id);
  EXPECT_EQ(near[0].candidates, 2u);  // the shifted landmark is 0.6003 m away, inside the gate
  const auto moved = layer.process({cluster(kPlace + Eigen::Vector3d(1.0, 0, 0), kYellow)}, 4);
  EXPECT_TRUE(moved[0].is_new);
  EXPECT_EQ(moved[0].candidates, 0u);
  EXPECT_EQ(moved[0].compared_id, 0u);
}

TEST(Decision, ALandmarkMatchesAtMostOneClusterPerFrame) {
  MapStore map;
  DecisionLayer layer(DecisionConfig{}, map);
  const std::uint64_t id = layer.process({cluster(kPlace, kYellow)}, 1)[0].landmark_id;
  // Two clusters both within every threshold of the landmark; the one 1 cm away scores lower
  // than the one 3 cm away and takes it although it comes second. The other, a second piece of
  // the same landmark, is absorbed: no new landmark, and the landmark merges only the first.
  const ClusterSummary far = cluster(kPlace + Eigen::Vector3d(0.03, 0, 0), kYellow);
  const ClusterSummary close = cluster(kPlace + Eigen::Vector3d(0.01, 0, 0), kYellow);
  const auto result = layer.process({far, close}, 2);
  EXPECT_FALSE(result[1].is_new);
  EXPECT_FALSE(result[1].absorbed);
  EXPECT_EQ(result[1].landmark_id, id);
  EXPECT_FALSE(result[0].is_new);
  EXPECT_TRUE(result[0].absorbed);
  EXPECT_EQ(result[0].landmark_id, id);
  EXPECT_LT(result[1].score, result[0].score);
  EXPECT_EQ(map.size(), 1u);
  EXPECT_EQ(map.get(id).observations, 2u);
  const Landmark merged = merge_observation(landmark_from_cluster(cluster(kPlace, kYellow), 1),
                                            close, 2, DecisionConfig{}.merge_decay);
  EXPECT_TRUE(map.get(id).mean.isApprox(merged.mean, 1e-6f));
}

// With an offset covariance C the Gaussian KL is against N(m_l, S_l + C) (docs/model.md section
// 6): a cluster 0.4 m from a landmark of spread (5 cm)^2 I, same shape, costs
//   without C: 1/2 0.4^2 / 0.05^2 = 32 nats > 25 (W2 = 0.4 m passes): a new landmark;
//   with C = (10 cm)^2 I, S = 0.0125 I: 1/2 [3 (0.0025 / 0.0125) - 3 + 3 ln 5 + 0.16 / 0.0125]
//   = 1/2 [0.6 - 3 + 4.8283 + 12.8] = 7.6141 nats: the same landmark.
TEST(Decision, TheOffsetCovarianceWidensTheLandmarkInTheGaussianKl) {
  const ClusterSummary moved = cluster(kPlace + Eigen::Vector3d(0.4, 0, 0), kYellow);
  std::vector<std::size_t> asked;
  const OffsetCovariance offset = [&](std::size_t i, const Landmark& lm) {
    asked.push_back(i);
    EXPECT_EQ(lm.id, 1u);
    return Eigen::Matrix3d(0.01 * Eigen::Matrix3d::Identity());
  };
  for (const bool use : {false, true}) {
    MapStore map;
    DecisionConfig cfg;
    cfg.use_offset_covariance = use;
    DecisionLayer layer(cfg, map);
    layer.process({cluster(kPlace, kYellow)}, 1, offset);  // no candidate: C is never asked for
    EXPECT_EQ(layer.match({moved}, offset)[0].is_new, !use);
    const ClusterDecision d = layer.process({moved}, 2, offset)[0];
    EXPECT_EQ(d.is_new, !use);
    EXPECT_NEAR(d.divergences.gaussian_kl, use ? 7.6141 : 32.0, 1e-3);
    EXPECT_NEAR(d.divergences.gaussian_w2, 0.4, 1e-6);
  }
  EXPECT_EQ(asked, (std::vector<std::size_t>{0, 0}));
  // Without a function C is 0, as with the switch off.
  MapStore map;
  DecisionLayer layer(DecisionConfig{}, map);
  layer.process({cluster(kPlace, kYellow)}, 1);
  EXPECT_TRUE(layer.process({moved}, 2)[0].is_new);
}

// With the offset covariance the location is judged against the filter's uncertainty, and W2, a
// bound in metres, gates only pairs without it (docs/model.md section 6). A cluster 0.6 m from a
// landmark of spread (5 cm)^2 I, same shape, colour and angles, W2 = 0.6 m > 0.5 m:
//   with C = (20 cm)^2 I, S = 0.0425 I: KL = 1/2 [3 (0.0025 / 0.0425) - 3 + 3 ln 17 + 0.36 /
//   0.0425] = 1/2 [0.17647 - 3 + 8.49964 + 8.47059] = 7.07335 nats: the same landmark, score
//   7.07335 / 25 = 0.28293 (no W2 term);
//   without C (switch off, or no function): W2 0.6 m and KL 72 nats: a new landmark.
TEST(Decision, WithTheOffsetCovarianceW2GatesNothing) {
  const ClusterSummary moved = cluster(kPlace + Eigen::Vector3d(0, 0.6, 0), kYellow);
  const OffsetCovariance offset = [](std::size_t, const Landmark&) {
    return Eigen::Matrix3d(0.04 * Eigen::Matrix3d::Identity());
  };
  for (const bool use : {false, true}) {
    MapStore map;
    DecisionConfig cfg;
    cfg.use_offset_covariance = use;
    DecisionLayer layer(cfg, map);
    layer.process({cluster(kPlace, kYellow)}, 1, offset);
    const ClusterDecision d = layer.match({moved}, offset)[0];
    EXPECT_EQ(d.is_new, !use);
    EXPECT_NEAR(d.divergences.gaussian_w2, 0.6, 1e-6);
    EXPECT_NEAR(d.divergences.gaussian_kl, use ? 7.07335 : 72.0, 1e-3);
    if (use) {
      EXPECT_NEAR(d.score, 0.28293, 1e-4);
    }
  }
  MapStore map;
  DecisionLayer layer(DecisionConfig{}, map);
  layer.process({cluster(kPlace, kYellow)}, 1);
  EXPECT_TRUE(layer.match({moved})[0].is_new);
}

// Candidates reach as far as the caller says when that is beyond search_radius (the pipeline: the
// filter's gate along its uncertainty of where the cluster lies). A cluster 1.0 m from its
// landmark (spread (5 cm)^2 I, same colour and angles), search_radius 0.8 m:
//   without a reach, or one below the radius: no candidate, a new landmark;
//   with reach 1.2 m and C = (35 cm)^2 I, S = 0.125 I: KL = 1/2 [3 (0.0025 / 0.125) - 3 +
//   3 ln 50 + 1 / 0.125] = 1/2 [0.06 - 3 + 11.73607 + 8] = 8.39803 nats: the same landmark.
TEST(Decision, CandidatesReachAsFarAsTheCallerSays) {
  const ClusterSummary moved = cluster(kPlace + Eigen::Vector3d(1.0, 0, 0), kYellow);
  const OffsetCovariance offset = [](std::size_t, const Landmark&) {
    return Eigen::Matrix3d(0.1225 * Eigen::Matrix3d::Identity());
  };
  MapStore map;
  DecisionLayer layer(DecisionConfig{}, map);
  const std::uint64_t id = layer.process({cluster(kPlace, kYellow)}, 1)[0].landmark_id;
  const ClusterDecision alone = layer.match({moved}, offset)[0];
  EXPECT_TRUE(alone.is_new);
  EXPECT_EQ(alone.candidates, 0u);
  EXPECT_EQ(layer.match({moved}, offset, [](std::size_t) { return 0.5; })[0].candidates, 0u);
  const ClusterDecision far = layer.match({moved}, offset, [](std::size_t) { return 1.2; })[0];
  EXPECT_EQ(far.candidates, 1u);
  EXPECT_FALSE(far.is_new);
  EXPECT_EQ(far.landmark_id, id);
  EXPECT_NEAR(far.divergences.gaussian_kl, 8.39803, 1e-3);
}

// A cluster that passes against no landmark is new, even when another cluster took the landmark
// it was compared with.
TEST(Decision, AClusterFailingEveryThresholdIsNewNotAbsorbed) {
  MapStore map;
  DecisionLayer layer(DecisionConfig{}, map);
  const std::uint64_t id = layer.process({cluster(kPlace, kYellow)}, 1)[0].landmark_id;
  const auto result = layer.process({cluster(kPlace, kYellow), cluster(kPlace, kBlue)}, 2);
  EXPECT_EQ(result[0].landmark_id, id);
  EXPECT_TRUE(result[1].is_new);
  EXPECT_FALSE(result[1].absorbed);
  EXPECT_EQ(result[1].compared_id, id);
  EXPECT_EQ(map.size(), 2u);
}

TEST(Decision, BestScoringCandidateWins) {
  MapStore map;
  DecisionLayer layer(DecisionConfig{}, map);
  const auto made = layer.process(
      {cluster(kPlace, kYellow), cluster(kPlace + Eigen::Vector3d(0.12, 0, 0), kYellow)}, 1);
  ASSERT_TRUE(made[0].is_new && made[1].is_new);
  const auto result = layer.process({cluster(kPlace + Eigen::Vector3d(0.08, 0, 0), kYellow)}, 2);
  EXPECT_EQ(result[0].landmark_id, made[1].landmark_id);  // 4 cm from the second, 8 from the first
  EXPECT_EQ(result[0].candidates, 2u);
  EXPECT_NEAR(result[0].score, decision_score(layer.config(), result[0].divergences), 1e-12);
  EXPECT_TRUE(decision_passes(layer.config(), result[0].divergences));
}

// The angle gate at the defaults is H^2 alone, symmetric in r = lambda_l / lambda_o
// (docs/model.md section 6, step 2): H^2 = 1 - 2 sqrt(r) / (1 + r) is 1 - 4 / 5 = 0.2 at r = 4 and
// r = 1/4, and 1 - 2 sqrt(10) / 11 = 0.42504 > 0.4 at r = 10 and 1/10. A view with four times the
// landmark's mean angle matches it although its KL, r - 1 - ln r = 3 - ln 4 = 1.6137 nats, is
// beyond max_exponential_kl; with that gate on it would be a new landmark.
TEST(Decision, TheAngleGateIsSymmetricInTheRateRatio) {
  for (const double r : {4.0, 0.25, 10.0, 0.1}) {
    MapStore map;
    DecisionLayer layer(DecisionConfig{}, map);
    const double lambda_l = 8.0;
    const std::uint64_t id =
        layer.process({cluster(kPlace, kYellow, 0.05, lambda_l)}, 1)[0].landmark_id;
    const auto seen = layer.process({cluster(kPlace, kYellow, 0.05, lambda_l / r)}, 2);
    const double h2 = 1.0 - 2.0 * std::sqrt(r) / (1.0 + r);
    EXPECT_NEAR(seen[0].divergences.exponential_h2, h2, 1e-9) << r;
    EXPECT_NEAR(seen[0].divergences.exponential_kl, r - 1.0 - std::log(r), 1e-9) << r;
    EXPECT_EQ(seen[0].is_new, r == 10.0 || r == 0.1) << r;
    EXPECT_EQ(seen[0].compared_id, id) << r;
  }
  DecisionConfig with_kl;
  with_kl.use_exponential_kl = true;
  MapStore map;
  DecisionLayer layer(with_kl, map);
  layer.process({cluster(kPlace, kYellow, 0.05, 8.0)}, 1);
  EXPECT_TRUE(layer.process({cluster(kPlace, kYellow, 0.05, 2.0)}, 2)[0].is_new);
  EXPECT_FALSE(layer.process({cluster(kPlace, kYellow, 0.05, 32.0)}, 3)[0].is_new);
}

TEST(Decision, CandidatesAreTheLandmarksWithinTheRadius) {
  // A 3,000-landmark map; the candidate count must equal a brute-force count of landmark means
  // within search_radius of each cluster mean.
  Rng rng(5);
  MapStore map;
  std::vector<Landmark> all;
  for (int i = 0; i < 3000; ++i) {
    Landmark lm = test::random_landmark(rng, kBins, 6.0);
    lm.id = map.add(lm);
    all.push_back(lm);
  }
  DecisionConfig cfg;
  cfg.search_radius = 0.4;
  DecisionLayer layer(cfg, map);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<ClusterSummary> clusters;
  for (int i = 0; i < 20; ++i)
    clusters.push_back(cluster({u(rng), u(rng), 1.0 + 0.3 * u(rng)}, i % kBins));
  const auto result = layer.process(clusters, 1);
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    std::size_t expected = 0;
    for (const Landmark& lm : all)
      expected += (lm.mean.cast<double>() - clusters[i].mu).norm() <= 0.4;
    EXPECT_EQ(result[i].candidates, expected) << "cluster " << i;
  }
}

// Moments of a weighted point set: the batch computation the merge must reproduce.
struct Moments {
  double n = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double mean_angle = 0.0;
};

Moments moments(const std::vector<Eigen::Vector3d>& pts, const std::vector<double>& angles,
                const std::vector<double>& w) {
  Moments m;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    m.n += w[i];
    m.mean += w[i] * pts[i];
    m.mean_angle += w[i] * angles[i];
  }
  m.mean /= m.n;
  m.mean_angle /= m.n;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    m.cov += w[i] * (pts[i] - m.mean) * (pts[i] - m.mean).transpose();
  }
  m.cov /= m.n;
  return m;
}

TEST(Decision, MergeEqualsPooledBatchStatistics) {
  // A landmark built from point set A (80 points) merged with a cluster of set B (120 points)
  // must carry the moments of A and B pooled, with A's points weighted by merge_decay.
  Rng rng(9);
  std::normal_distribution<double> g(0.0, 0.05);
  std::exponential_distribution<double> e(2.0);
  std::vector<Eigen::Vector3d> a, b;
  std::vector<double> aa, ab;
  for (int i = 0; i < 80; ++i)
    a.emplace_back(0.3 + g(rng), 0.2 + 2 * g(rng), g(rng)), aa.push_back(e(rng));
  for (int i = 0; i < 120; ++i)
    b.emplace_back(0.33 + g(rng), 0.2 + g(rng), g(rng)), ab.push_back(e(rng));
  for (const double decay : {1.0, 0.5}) {
    const Moments ma = moments(a, aa, std::vector<double>(a.size(), 1.0));
    const Moments mb = moments(b, ab, std::vector<double>(b.size(), 1.0));
    Landmark lm;
    lm.mean = ma.mean.cast<float>();
    lm.covariance = ma.cov.cast<float>();
    lm.colour_probs = Eigen::VectorXf::Constant(2, 0.5f);
    lm.lambda = static_cast<float>(1.0 / ma.mean_angle);
    lm.weight = 80.0f;
    lm.first_seen = 10;
    lm.last_seen = 20;
    lm.observations = 4;
    ClusterSummary c;
    c.n_points = 120;
    c.mu = mb.mean;
    c.sigma = mb.cov;
    c.colour_probs = Eigen::Vector2d(0.25, 0.75);
    c.lambda = 1.0 / mb.mean_angle;
    const Landmark merged = merge_observation(lm, c, 30, decay);

    std::vector<Eigen::Vector3d> all = a;
    all.insert(all.end(), b.begin(), b.end());
    std::vector<double> angles = aa;
    angles.insert(angles.end(), ab.begin(), ab.end());
    std::vector<double> w(a.size(), decay);
    w.insert(w.end(), b.size(), 1.0);
    const Moments pooled = moments(all, angles, w);
    // Float storage of the landmark: about 7 significant digits.
    EXPECT_LT((merged.mean.cast<double>() - pooled.mean).norm(), 1e-6) << decay;
    EXPECT_LT((merged.covariance.cast<double>() - pooled.cov).norm(), 1e-6 * pooled.cov.norm());
    EXPECT_NEAR(1.0 / merged.lambda, pooled.mean_angle, 1e-6 * pooled.mean_angle);
    EXPECT_NEAR(merged.weight, 80.0 * decay + 120.0, 1e-3);
    // Colour: pooled bin frequencies 80 d (0.5, 0.5) + 120 (0.25, 0.75), normalised.
    EXPECT_NEAR(merged.colour_probs[0], (40.0 * decay + 30.0) / (80.0 * decay + 120.0), 1e-6);
    EXPECT_EQ(merged.observations, 5u);
    EXPECT_EQ(merged.last_seen, 30);
    EXPECT_EQ(merged.first_seen, 10);
  }
}

TEST(Decision, MatchedLandmarkIsUpdatedInTheMap) {
  MapStore map;
  DecisionLayer layer(DecisionConfig{}, map);
  const ClusterSummary c1 = cluster(kPlace, kYellow, 0.05, 2.0, 100);
  const ClusterSummary c2 = cluster(kPlace + Eigen::Vector3d(0.02, 0, 0), kYellow, 0.05, 2.0, 100);
  const std::uint64_t id = layer.process({c1}, 1000)[0].landmark_id;
  layer.process({c2}, 2000);
  const Landmark lm = map.get(id);
  // Weights 0.9 * 100 and 100: mean x = 1.0 + 0.02 * 100 / 190.
  EXPECT_NEAR(lm.mean.x(), 1.0 + 0.02 * 100.0 / 190.0, 1e-6);
  EXPECT_EQ(lm.observations, 2u);
  EXPECT_EQ(lm.first_seen, 1000);
  EXPECT_EQ(lm.last_seen, 2000);
  EXPECT_NEAR(lm.weight, 190.0, 1e-3);
}

TEST(Decision, SecondSessionMatchesTheFirstSessionsLandmarks) {
  std::string dir = (std::filesystem::temp_directory_path() / "decision_test.XXXXXX").string();
  ASSERT_NE(::mkdtemp(dir.data()), nullptr);
  const std::string file = dir + "/map.db";
  const std::vector<ClusterSummary> frame = {
      cluster(kPlace, kYellow), cluster({-1.0, 0.0, 0.5}, kBlue), cluster({0.0, 2.0, 0.3}, 0)};
  std::vector<std::uint64_t> ids;
  {
    MapStore map;
    DecisionLayer layer(DecisionConfig{}, map);
    for (const auto& d : layer.process(frame, 1)) ids.push_back(d.landmark_id);
    map.save(file);
  }
  MapStore map = MapStore::load(file);
  DecisionLayer layer(DecisionConfig{}, map);
  const auto result = layer.process(frame, 2);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    EXPECT_FALSE(result[i].is_new);
    EXPECT_EQ(result[i].landmark_id, ids[i]);
  }
  EXPECT_EQ(layer.process({cluster({5.0, 5.0, 0.0}, 1)}, 3)[0].landmark_id, 4u);
  std::filesystem::remove_all(dir);
}

TEST(Decision, FramesWithoutColourAndEmptyFramesWork) {
  MapStore map;
  DecisionLayer layer(DecisionConfig{}, map);
  EXPECT_TRUE(layer.process({}, 1).empty());
  EXPECT_EQ(map.size(), 0u);
  ClusterSummary c = cluster(kPlace, 0);
  c.colour_probs.resize(0);
  const auto first = layer.process({c}, 2);
  const auto second = layer.process({c}, 3);
  EXPECT_FALSE(second[0].is_new);
  EXPECT_EQ(second[0].landmark_id, first[0].landmark_id);
  EXPECT_EQ(second[0].divergences.categorical_kl, 0.0);
}

TEST(Decision, BadClustersAreRefusedAndLeaveTheMapUnchanged) {
  MapStore map;
  DecisionLayer layer(DecisionConfig{}, map);
  layer.process({cluster(kPlace, kYellow)}, 1);
  const Landmark before = map.get(1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<ClusterSummary> bad(6, cluster(kPlace, kYellow));
  bad[0].mu.x() = nan;
  bad[1].n_points = 0;
  bad[2].lambda = -1.0;
  bad[3].sigma(0, 0) = -0.5;
  bad[4].colour_probs = Eigen::VectorXd::Constant(3, 1.0 / 3.0);
  bad[5].colour_probs[0] = std::numeric_limits<double>::infinity();
  for (const ClusterSummary& b : bad) {
    try {
      layer.process({cluster(kPlace, kYellow), b}, 2);
      ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("cluster 1: "), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(map.size(), 1u);
  EXPECT_EQ(map.get(1).observations, before.observations);
  EXPECT_EQ(map.get(1).mean, before.mean);
}

TEST(Decision, ConfigIsValidatedAndNamesTheField) {
  EXPECT_NO_THROW(check_config(DecisionConfig{}));
  const auto error = test::config_error<DecisionConfig>;
  EXPECT_NE(error("decision: {search_radius: 0}").find("decision/search_radius"),
            std::string::npos);
  EXPECT_NE(error("decision: {max_exponential_h2: 1.5}").find("decision/max_exponential_h2"),
            std::string::npos);
  EXPECT_NE(error("decision: {merge_decay: 0}").find("decision/merge_decay"), std::string::npos);
  EXPECT_NE(error("decision: {weight_gaussian_kl: -1}").find("decision/weight_gaussian_kl"),
            std::string::npos);
  EXPECT_NE(error("decision: {covariance_floor: .nan}").find("decision/covariance_floor"),
            std::string::npos);
  EXPECT_EQ(error("decision: {max_gaussian_kl: .inf}"),
            "decision/max_gaussian_kl: '.inf' is not a finite number in yaml");
  EXPECT_EQ(error("decision: {search_radius: 0.5, use_exponential_h2: false}"), "");
  DecisionConfig bad;
  bad.max_gaussian_w2 = -1.0;
  MapStore map;
  EXPECT_THROW(DecisionLayer(bad, map), ConfigError);
}

TEST(Decision, SameInputGivesTheSameOutput) {
  // Three frames of 15 random clusters into two fresh maps: identical decisions and landmarks.
  const auto run = [] {
    Rng rng(21);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    MapStore map;
    DecisionLayer layer(DecisionConfig{}, map);
    std::vector<std::uint64_t> ids;
    for (int frame = 0; frame < 3; ++frame) {
      std::vector<ClusterSummary> clusters;
      for (int i = 0; i < 15; ++i) {
        clusters.push_back(cluster({u(rng), u(rng), u(rng)}, i % kBins, 0.04 + 0.02 * u(rng)));
      }
      for (const ClusterDecision& d : layer.process(clusters, frame)) ids.push_back(d.landmark_id);
    }
    std::vector<float> means;
    for (const Landmark& lm : map.all())
      means.insert(means.end(), lm.mean.data(), lm.mean.data() + 3);
    return std::make_pair(ids, means);
  };
  EXPECT_EQ(run(), run());
}

// config/default.yaml lists every field of the section, in visit order, with its default.
TEST(Decision, DefaultYamlListsEveryFieldWithItsDefault) {
  const YamlParamSource yaml = YamlParamSource::from_file(test::repo_file("config/default.yaml"));
  EXPECT_EQ(yaml.keys(DecisionConfig::kSection), field_names(DecisionConfig{}));
  EXPECT_EQ(test::field_values<DecisionConfig>(load_config<DecisionConfig>(yaml)),
            test::field_values(DecisionConfig{}));
}

// match() makes process()'s decisions without touching the map: a match, an absorbed second piece
// and an unmatched cluster (id 0, no landmark made), the map's landmarks and next id as before.
TEST(Decision, MatchDecidesAsProcessAndLeavesTheMap) {
  MapStore map, copy;
  DecisionLayer layer(DecisionConfig{}, map), twin(DecisionConfig{}, copy);
  layer.process({cluster(kPlace, kYellow)}, 1);
  twin.process({cluster(kPlace, kYellow)}, 1);
  const std::vector<ClusterSummary> frame = {cluster(kPlace + Eigen::Vector3d(0.03, 0, 0), kYellow),
                                             cluster(kPlace + Eigen::Vector3d(0.01, 0, 0), kYellow),
                                             cluster(kPlace, kBlue)};
  const Landmark before = map.get(1);
  const auto matched = layer.match(frame);
  const auto processed = twin.process(frame, 2);
  ASSERT_EQ(matched.size(), 3u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(matched[i].landmark_id, processed[i].landmark_id);
    EXPECT_EQ(matched[i].absorbed, processed[i].absorbed);
    EXPECT_EQ(matched[i].score, processed[i].score);
  }
  EXPECT_TRUE(matched[0].absorbed);
  EXPECT_TRUE(matched[2].is_new);
  EXPECT_EQ(matched[2].landmark_id, 0u);
  EXPECT_EQ(matched[2].compared_id, processed[2].compared_id);
  EXPECT_NE(processed[2].landmark_id, 0u);
  EXPECT_EQ(map.size(), 1u);
  EXPECT_EQ(map.next_id(), 2u);
  EXPECT_EQ(map.get(1).mean, before.mean);
  EXPECT_EQ(map.get(1).observations, before.observations);
}

}  // namespace
}  // namespace signature_slam
