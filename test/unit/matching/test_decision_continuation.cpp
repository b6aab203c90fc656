// Parts of a landmark in the decision layer (decision.hpp, step 3; docs/model.md section 6): a
// cluster whose mixture component was associated with a landmark, or a second piece of a landmark
// another cluster took, is absorbed by it when only the angle gates reject the pair, and only
// then: not for another colour, another place, a landmark out of reach, or with the switches set
// otherwise. A second piece is judged as a piece: its place in metres (W2) and its colour up to
// its share of the object in view; so is a continued component's place; a piece of an object seen
// for the first time that touches its larger piece is absorbed by the landmark that piece becomes.
// The landmark is left unchanged and match() decides as process() does.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "signature_slam/matching/decision.hpp"

namespace signature_slam {
namespace {

constexpr int kBins = 10;
constexpr int kYellow = 2;
constexpr int kBlue = 7;
const Eigen::Vector3d kPlace(1.0, 0.5, 0.8);

// A cluster of 100 points around `mu`, spread 5 cm, colour mostly in bin `peak`, angle rate lambda.
ClusterSummary cluster(const Eigen::Vector3d& mu, int peak, double lambda) {
  ClusterSummary c;
  c.n_points = 100;
  c.mu = mu;
  c.sigma = Eigen::Matrix3d::Identity() * 0.05 * 0.05;
  c.colour_probs = Eigen::VectorXd::Constant(kBins, 0.02);
  c.colour_probs[peak] = 1.0 - 0.02 * (kBins - 1);
  c.lambda = lambda;
  return c;
}

// The landmark is a whole object with angle rate 2; the view now shows one flat face, rate 40:
// KL(Exp(40) || Exp(2)) = ln 20 + 2/40 - 1 = 2.0457 nats > 1.5 and
// H^2 = 1 - 2 sqrt(40 * 2) / 42 = 0.5741 > 0.4, while place and colour agree.
ClusterSummary flat_face() {
  return cluster(kPlace + Eigen::Vector3d(0.01, 0, 0), kYellow, 40.0);
}

struct Layer {
  explicit Layer(DecisionConfig config = {}) : layer(config, map) {
    id = layer.process({cluster(kPlace, kYellow, 2.0)}, 1)[0].landmark_id;
  }
  Continuation continues(std::uint64_t landmark) const {
    return [landmark](std::size_t) { return landmark; };
  }
  MapStore map;
  DecisionLayer layer;
  std::uint64_t id = 0;
};

TEST(DecisionContinuation, OnlyTheAngleGatesRejectTheFlatFace) {
  Layer l;
  const ClusterDecision d = l.layer.process({flat_face()}, 2)[0];
  EXPECT_TRUE(d.is_new);
  EXPECT_EQ(d.compared_id, l.id);
  EXPECT_NEAR(d.divergences.exponential_kl, std::log(20.0) + 0.05 - 1.0, 1e-9);
  EXPECT_NEAR(d.divergences.exponential_h2, 1.0 - 2.0 * std::sqrt(80.0) / 42.0, 1e-9);
  const DecisionConfig c;
  EXPECT_LT(d.divergences.categorical_kl, c.max_categorical_kl);
  EXPECT_LT(d.divergences.gaussian_w2, c.max_gaussian_w2);
  EXPECT_LT(d.divergences.gaussian_kl, c.max_gaussian_kl);
}

TEST(DecisionContinuation, AContinuedComponentKeepsItsLandmarkUnchanged) {
  Layer l;
  const Landmark before = l.map.get(l.id);
  const ClusterDecision d = l.layer.process({flat_face()}, 2, {}, {}, l.continues(l.id))[0];
  EXPECT_FALSE(d.is_new);
  EXPECT_TRUE(d.absorbed);
  EXPECT_TRUE(d.continued);
  EXPECT_EQ(d.landmark_id, l.id);
  EXPECT_EQ(d.compared_id, l.id);
  ASSERT_EQ(l.map.size(), 1u);
  const Landmark after = l.map.get(l.id);
  EXPECT_EQ(after.observations, before.observations);
  EXPECT_EQ(after.lambda, before.lambda);
  EXPECT_EQ(after.mean, before.mean);
  EXPECT_EQ(after.last_seen, before.last_seen);
}

TEST(DecisionContinuation, MatchDecidesAsProcessDoes) {
  Layer l;
  const ClusterDecision d = l.layer.match({flat_face()}, {}, {}, l.continues(l.id))[0];
  EXPECT_TRUE(d.absorbed);
  EXPECT_TRUE(d.continued);
  EXPECT_EQ(d.landmark_id, l.id);
}

TEST(DecisionContinuation, APassingPairIsAMatchNotAContinuation) {
  Layer l;
  const ClusterSummary same = cluster(kPlace + Eigen::Vector3d(0.01, 0, 0), kYellow, 2.5);
  const ClusterDecision d = l.layer.process({same}, 2, {}, {}, l.continues(l.id))[0];
  EXPECT_FALSE(d.absorbed);
  EXPECT_FALSE(d.continued);
  EXPECT_EQ(d.landmark_id, l.id);
  EXPECT_EQ(l.map.get(l.id).observations, 2u);
}

TEST(DecisionContinuation, AnotherColourIsANewLandmark) {
  Layer l;
  ClusterSummary blue = flat_face();
  blue.colour_probs = cluster(kPlace, kBlue, 40.0).colour_probs;
  const ClusterDecision d = l.layer.process({blue}, 2, {}, {}, l.continues(l.id))[0];
  EXPECT_TRUE(d.is_new);
  EXPECT_FALSE(d.continued);
  EXPECT_EQ(l.map.size(), 2u);
}

TEST(DecisionContinuation, AnotherPlaceIsANewLandmark) {
  // 0.6 m away: inside the search radius (0.8 m), beyond W2's 0.5 m.
  Layer l;
  ClusterSummary moved = flat_face();
  moved.mu = kPlace + Eigen::Vector3d(0, 0, -0.6);
  const ClusterDecision d = l.layer.process({moved}, 2, {}, {}, l.continues(l.id))[0];
  EXPECT_EQ(d.candidates, 1u);
  EXPECT_TRUE(d.is_new);
  EXPECT_FALSE(d.continued);
}

TEST(DecisionContinuation, ALandmarkOutOfReachIsNoContinuation) {
  Layer l;
  ClusterSummary far = flat_face();
  far.mu = kPlace + Eigen::Vector3d(1.0, 0, 0);
  const ClusterDecision d = l.layer.process({far}, 2, {}, {}, l.continues(l.id))[0];
  EXPECT_EQ(d.candidates, 0u);
  EXPECT_TRUE(d.is_new);
}

TEST(DecisionContinuation, AnotherLandmarksComponentIsNoContinuation) {
  Layer l;
  const ClusterDecision d = l.layer.process({flat_face()}, 2, {}, {}, l.continues(l.id + 1))[0];
  EXPECT_TRUE(d.is_new);
}

TEST(DecisionContinuation, ASecondPieceIsJudgedOnPlaceAndColour) {
  // The whole object matches its landmark; the flat face beside it, in the same frame, is a part.
  Layer l;
  const ClusterSummary whole = cluster(kPlace, kYellow, 2.5);
  const auto d = l.layer.process({flat_face(), whole}, 2);
  EXPECT_FALSE(d[1].absorbed);
  EXPECT_EQ(d[1].landmark_id, l.id);
  EXPECT_TRUE(d[0].absorbed);
  EXPECT_FALSE(d[0].continued);
  EXPECT_EQ(d[0].landmark_id, l.id);
  EXPECT_EQ(l.map.size(), 1u);
  EXPECT_EQ(l.map.get(l.id).observations, 2u);
  // With the angle gates on parts, the face is a new landmark (the rule of the thesis).
  DecisionConfig strict;
  strict.part_angle_gates = true;
  Layer s(strict);
  const auto e = s.layer.process({flat_face(), whole}, 2, {}, {}, s.continues(s.id));
  EXPECT_FALSE(e[1].absorbed);
  EXPECT_TRUE(e[0].is_new);
  EXPECT_EQ(s.map.size(), 2u);
}

TEST(DecisionContinuation, ASecondPieceOfAnotherColourIsANewLandmark) {
  Layer l;
  ClusterSummary blue = flat_face();
  blue.colour_probs = cluster(kPlace, kBlue, 40.0).colour_probs;
  const auto d = l.layer.process({blue, cluster(kPlace, kYellow, 2.5)}, 2);
  EXPECT_TRUE(d[0].is_new);
  EXPECT_EQ(l.map.size(), 2u);
}

// The frame's whole view of the object (it takes the landmark) beside a piece of it.
std::vector<ClusterDecision> beside_the_whole(DecisionConfig config, const ClusterSummary& piece) {
  Layer l(config);
  return l.layer.process({piece, cluster(kPlace, kYellow, 2.5)}, 2);
}

TEST(DecisionContinuation, ASecondPieceOffTheCentreIsJudgedInMetres) {
  // A face 0.4 m along x of a landmark of spread 5 cm: with equal covariances
  // KL = 0.5 (0.4 / 0.05)^2 = 32 nats > 25, while W2 = |0.4 m| <= 0.5 m.
  ClusterSummary face = flat_face();
  face.mu = kPlace + Eigen::Vector3d(0.4, 0, 0);
  const auto d = beside_the_whole({}, face);
  EXPECT_NEAR(d[0].divergences.gaussian_kl, 32.0, 1e-3);
  EXPECT_NEAR(d[0].divergences.gaussian_w2, 0.4, 1e-6);
  EXPECT_TRUE(d[0].absorbed);
  EXPECT_EQ(d[0].landmark_id, d[1].landmark_id);
  DecisionConfig off;
  off.piece_bounds = false;
  EXPECT_TRUE(beside_the_whole(off, face)[0].is_new);
  // 0.6 m off, beyond W2's bound as well: a new landmark.
  face.mu = kPlace + Eigen::Vector3d(0.6, 0, 0);
  EXPECT_TRUE(beside_the_whole({}, face)[0].is_new);
}

TEST(DecisionContinuation, AContinuedPieceAloneIsStillJudgedInMetres) {
  // The same face 0.4 m off (KL 32 nats > 25, W2 0.4 m <= 0.5 m), now without the whole in the
  // frame, its component continuing the landmark: still a piece of it.
  ClusterSummary face = flat_face();
  face.mu = kPlace + Eigen::Vector3d(0.4, 0, 0);
  Layer l;
  const ClusterDecision d = l.layer.process({face}, 2, {}, {}, l.continues(l.id))[0];
  EXPECT_NEAR(d.divergences.gaussian_kl, 32.0, 1e-3);
  EXPECT_TRUE(d.absorbed);
  EXPECT_TRUE(d.continued);
  EXPECT_EQ(d.landmark_id, l.id);
  DecisionConfig off;
  off.piece_bounds = false;
  Layer without(off);
  EXPECT_TRUE(without.layer.process({face}, 2, {}, {}, without.continues(without.id))[0].is_new);
  // Its share of the object is unknown, so the colour bound stays max_categorical_kl: the
  // colours a piece of share 0.2 may carry (0.716 nats, next test) make it a new landmark here.
  face.colour_probs = Eigen::VectorXd::Constant(kBins, 0.02);
  face.colour_probs[kYellow] = 0.5;
  face.colour_probs[kBlue] = 0.34;
  EXPECT_TRUE(l.layer.process({face}, 3, {}, {}, l.continues(l.id))[0].is_new);
}

TEST(DecisionContinuation, ASmallPieceMayCarryAFewOfTheObjectsColours) {
  // 25 points beside the whole's 100: share w = 0.2, colour bound -ln 0.2 = 1.609 nats. The
  // piece holds 0.5 yellow, 0.34 blue, 0.02 elsewhere; against the landmark's 0.82 / 0.02:
  // KL = 0.5 ln(0.5 / 0.82) + 0.34 ln(0.34 / 0.02) = 0.7160 nats, over 0.5 and under 1.609.
  ClusterSummary piece = flat_face();
  piece.n_points = 25;
  piece.colour_probs[kYellow] = 0.5;
  piece.colour_probs[kBlue] = 0.34;
  const auto d = beside_the_whole({}, piece);
  EXPECT_NEAR(d[0].divergences.categorical_kl,
              0.5 * std::log(0.5 / 0.82) + 0.34 * std::log(0.34 / 0.02), 1e-6);
  EXPECT_TRUE(d[0].absorbed);
  DecisionConfig off;
  off.piece_bounds = false;
  EXPECT_TRUE(beside_the_whole(off, piece)[0].is_new);
  // As large as the whole (w = 0.5, bound ln 2 = 0.693 nats < 0.716), the same piece is new.
  ClusterSummary large = piece;
  large.n_points = 100;
  EXPECT_TRUE(beside_the_whole({}, large)[0].is_new);
  // Blue at the share 0.2: KL = 0.82 ln(0.82 / 0.02) + 0.02 ln(0.02 / 0.82) = 2.971 > 1.609.
  piece.colour_probs = cluster(kPlace, kBlue, 40.0).colour_probs;
  EXPECT_TRUE(beside_the_whole({}, piece)[0].is_new);
}

// Whether the clusters of a frame touch: all of them, or none.
Touching touch(bool all) {
  return [all](std::size_t, std::size_t) { return all; };
}

TEST(DecisionContinuation, AnObjectCutAtFirstSightIsOneLandmark) {
  // An empty map; the sampler cut the object into a whole of 100 points and a face of 25 that
  // touches it, 0.3 m off (W2 = 0.3 m <= 0.5 m; KL = 0.5 (0.3 / 0.05)^2 = 18 nats; share 0.2).
  ClusterSummary face = flat_face();
  face.n_points = 25;
  face.mu = kPlace + Eigen::Vector3d(0.3, 0, 0);
  const std::vector<ClusterSummary> frame = {face, cluster(kPlace, kYellow, 2.5)};
  MapStore map;
  DecisionLayer layer(DecisionConfig{}, map);
  const auto d = layer.process(frame, 1, {}, {}, {}, touch(true));
  ASSERT_EQ(map.size(), 1u);
  EXPECT_TRUE(d[1].is_new);
  EXPECT_EQ(d[1].landmark_id, 1u);
  EXPECT_TRUE(d[0].absorbed);
  EXPECT_FALSE(d[0].is_new);
  EXPECT_EQ(d[0].landmark_id, 1u);
  EXPECT_NEAR(d[0].divergences.gaussian_w2, 0.3, 1e-9);
  EXPECT_NEAR(d[0].divergences.gaussian_kl, 18.0, 1e-9);
  EXPECT_EQ(map.get(1).weight, 100.0f);  // the piece is not merged
  // match() makes no landmark, so nothing takes the piece: both are unmatched.
  MapStore empty;
  const auto m = DecisionLayer(DecisionConfig{}, empty).match(frame);
  EXPECT_TRUE(m[0].is_new && m[1].is_new);
  EXPECT_EQ(m[0].landmark_id, 0u);
}

TEST(DecisionContinuation, ObjectsApartOrOfAnotherColourAreTwoLandmarks) {
  ClusterSummary face = flat_face();
  face.n_points = 25;
  face.mu = kPlace + Eigen::Vector3d(0.3, 0, 0);
  const ClusterSummary whole = cluster(kPlace, kYellow, 2.5);
  const auto landmarks = [&](DecisionConfig config, const ClusterSummary& piece, bool touching) {
    MapStore map;
    DecisionLayer(config, map).process({piece, whole}, 1, {}, {}, {}, touch(touching));
    return map.size();
  };
  EXPECT_EQ(landmarks({}, face, true), 1u);
  EXPECT_EQ(landmarks({}, face, false), 2u);  // a gap between them: two objects
  DecisionConfig off;
  off.new_landmark_pieces = false;
  EXPECT_EQ(landmarks(off, face, true), 2u);
  ClusterSummary blue = face;
  blue.colour_probs = cluster(kPlace, kBlue, 40.0).colour_probs;
  EXPECT_EQ(landmarks({}, blue, true), 2u);
  ClusterSummary far = face;
  far.mu = kPlace + Eigen::Vector3d(0.6, 0, 0);  // beyond W2's bound
  EXPECT_EQ(landmarks({}, far, true), 2u);
}

TEST(DecisionContinuation, TheSwitchTurnsItOff) {
  DecisionConfig off;
  off.use_continuation = false;
  Layer l(off);
  const ClusterDecision d = l.layer.process({flat_face()}, 2, {}, {}, l.continues(l.id))[0];
  EXPECT_TRUE(d.is_new);
  EXPECT_FALSE(d.continued);
}

}  // namespace
}  // namespace signature_slam
