// When tracking is lost (loss_watch.hpp; docs/model.md section 11): frames in a row whose
// associations all failed, with two landmarks or more among the failures; one success, or a frame
// with nothing to associate, starts the count over.
#include <gtest/gtest.h>

#include "signature_slam/pipeline/loss_watch.hpp"

namespace signature_slam {
namespace {

MeasurementOutcome outcome(std::uint64_t id, MeasurementStatus status) {
  MeasurementOutcome o;
  o.landmark_id = id;
  o.status = status;
  return o;
}

// A cluster made a new landmark although landmark `near` lay within the search radius.
ClusterDecision new_beside(std::uint64_t near) {
  ClusterDecision d;
  d.is_new = true;
  d.landmark_id = 100 + near;
  d.compared_id = near;
  d.candidates = near == 0 ? 0 : 1;
  return d;
}

const std::vector<MeasurementOutcome> kGated7 = {outcome(7, MeasurementStatus::kGated)};
const std::vector<MeasurementOutcome> kGated8 = {outcome(8, MeasurementStatus::kGated)};

TEST(LossWatch, OneLandmarkFailingAloneIsNoLoss) {
  // The same landmark gated frame after frame: its own estimate may be what is wrong.
  LossWatch watch(5);
  for (int frame = 0; frame < 50; ++frame) EXPECT_FALSE(watch.add(kGated7, {})) << frame;
}

TEST(LossWatch, TwoLandmarksFailingForTheFramesAreALoss) {
  LossWatch watch(5);
  EXPECT_FALSE(watch.add(kGated7, {}));
  for (int frame = 1; frame < 4; ++frame) EXPECT_FALSE(watch.add(kGated7, {})) << frame;
  EXPECT_TRUE(watch.add(kGated8, {}));  // the fifth frame, the second landmark
  // The watch starts over: five more frames are needed.
  for (int frame = 0; frame < 4; ++frame) EXPECT_FALSE(watch.add(kGated7, {new_beside(8)}));
  EXPECT_TRUE(watch.add(kGated7, {}));
}

TEST(LossWatch, ANewClusterBesideALandmarkIsAFailure) {
  LossWatch watch(2);
  EXPECT_FALSE(watch.add({}, {new_beside(3)}));
  EXPECT_TRUE(watch.add({}, {new_beside(4)}));
  // A new cluster with no landmark near is no evidence either way: it starts the count over.
  EXPECT_FALSE(watch.add({}, {new_beside(3)}));
  EXPECT_FALSE(watch.add({}, {new_beside(0)}));
  EXPECT_FALSE(watch.add({}, {new_beside(4)}));
}

TEST(LossWatch, OneAcceptedMatchStartsTheCountOver) {
  for (const MeasurementStatus ok :
       {MeasurementStatus::kAccepted, MeasurementStatus::kReinserted}) {
    LossWatch watch(3);
    EXPECT_FALSE(watch.add(kGated7, {}));
    EXPECT_FALSE(watch.add(kGated8, {}));
    EXPECT_FALSE(watch.add({outcome(8, MeasurementStatus::kGated), outcome(9, ok)}, {}));
    EXPECT_FALSE(watch.add(kGated7, {}));
    EXPECT_FALSE(watch.add(kGated8, {}));
    EXPECT_TRUE(watch.add(kGated7, {}));
  }
}

TEST(LossWatch, OtherOutcomesAreNoEvidence) {
  // Added landmarks, duplicates (absorbed parts) and a full state neither fail nor succeed, so a
  // frame of only those starts the count over.
  LossWatch watch(2);
  EXPECT_FALSE(watch.add(kGated7, {}));
  EXPECT_FALSE(
      watch.add({outcome(9, MeasurementStatus::kAdded), outcome(7, MeasurementStatus::kDuplicate),
                 outcome(5, MeasurementStatus::kStateFull)},
                {}));
  EXPECT_FALSE(watch.add(kGated8, {}));
  EXPECT_TRUE(watch.add(kGated7, {}));
}

TEST(LossWatch, ResetStartsOver) {
  LossWatch watch(2);
  EXPECT_FALSE(watch.add(kGated7, {}));
  watch.reset();
  EXPECT_FALSE(watch.add(kGated8, {}));
  EXPECT_TRUE(watch.add(kGated7, {}));
}

}  // namespace
}  // namespace signature_slam
