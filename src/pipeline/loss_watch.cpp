// LossWatch (loss_watch.hpp).
#include "signature_slam/pipeline/loss_watch.hpp"

namespace signature_slam {

bool LossWatch::add(const std::vector<MeasurementOutcome>& outcomes,
                    const std::vector<ClusterDecision>& decisions) {
  bool accepted = false;
  std::set<std::uint64_t> failed;
  for (const MeasurementOutcome& o : outcomes) {
    accepted = accepted || o.status == MeasurementStatus::kAccepted ||
               o.status == MeasurementStatus::kReinserted;
    if (o.status == MeasurementStatus::kGated) failed.insert(o.landmark_id);
  }
  for (const ClusterDecision& d : decisions) {
    if (d.is_new && d.candidates > 0) failed.insert(d.compared_id);
  }
  if (accepted || failed.empty()) {
    reset();
    return false;
  }
  ++failed_frames_;
  failed_landmarks_.insert(failed.begin(), failed.end());
  if (failed_frames_ < frames_ || failed_landmarks_.size() < 2) return false;
  reset();
  return true;
}

void LossWatch::reset() {
  failed_frames_ = 0;
  failed_landmarks_.clear();
}

}  // namespace signature_slam
