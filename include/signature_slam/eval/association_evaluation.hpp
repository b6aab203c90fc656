// Association quality of a run over a sequence whose points carry ground-truth object ids (the
// simulator's label field: 0 the room's structure, >= 1 an object), for scripts/benchmark.
//
// Each mapped cluster takes the majority object of the raw points that went into its observation
// rows. A landmark belongs to the object of the
// cluster that created it. Per object, a *visit* is a run of frames in which some mapped cluster
// of the object is seen, with gaps shorter than `visit_gap_s`; a *revisit* is a visit of an object
// that already had a landmark when the visit began (the robot comes back to it).
//  - precision: of the matches made during revisits to landmarks older than the visit, the
//    share whose landmark belongs to the cluster's object;
//  - duplicates: the share of revisits during which a cluster of the object made a new landmark
//    instead of matching;
//  - objects seen: the objects that, in at least one frame, were the majority object of
//    `seen_rows` observation rows or more (enough for a mappable cluster), mapped or not.
// Clusters of the structure (object 0) are not scored; landmarks of an earlier session (not made
// in this run) are not scored either.
#pragma once

#include <cstdint>
#include <map>
#include <set>

#include "signature_slam/common/types.hpp"
#include "signature_slam/pipeline/pipeline.hpp"

namespace signature_slam {

struct AssociationScores {
  std::size_t revisit_matches = 0;     // matches during revisits to landmarks older than the visit
  std::size_t correct_matches = 0;     // of those, to a landmark of the cluster's object
  std::size_t revisits = 0;            // visits of objects that already had a landmark
  std::size_t duplicate_revisits = 0;  // revisits that made a new landmark of the object
  std::size_t object_landmarks = 0;    // landmarks made from clusters of objects
  std::size_t objects = 0;             // distinct objects that got a landmark
  std::size_t objects_seen = 0;        // distinct objects seen in enough rows of one frame

  /// correct / revisit matches (1 when there was no revisit match).
  double precision() const;
  /// duplicate revisits / revisits (0 when there was no revisit).
  double duplicate_share() const;
};

class AssociationScorer {
 public:
  /// Throws std::invalid_argument unless visit_gap_s is finite and > 0 and seen_rows >= 1.
  static constexpr double kVisitGapS = 2.0;  // s, the default visit gap

  explicit AssociationScorer(double visit_gap_s = kVisitGapS, std::size_t seen_rows = 1);

  /// Scores one processed frame. `cloud` is the frame's input (labels required: throws
  /// std::invalid_argument if it has none or `report` does not belong to it).
  void add(const RawCloud& cloud, const FrameReport& report);

  const AssociationScores& scores() const { return scores_; }

 private:
  struct Visit {
    std::size_t start_frame = 0;  // frame the current visit began
    double last_seen_s = 0.0;     // s, stamp of the object's last mapped cluster
    bool revisit = false;         // the object had a landmark when the visit began
    bool duplicated = false;      // this revisit already made a new landmark
  };
  struct Origin {
    std::uint32_t object = 0;  // object of the creating cluster
    std::size_t created_frame = 0;
  };

  void score(std::uint32_t object, const ClusterDecision& decision, double stamp_s);

  double visit_gap_s_;
  std::size_t seen_rows_;
  std::size_t frame_ = 0;
  std::map<std::uint32_t, Visit> visits_;        // per object
  std::map<std::uint32_t, std::size_t> mapped_;  // landmarks made per object
  std::map<std::uint64_t, Origin> origins_;      // per landmark made in this run
  std::set<std::uint32_t> seen_;                 // objects seen in at least seen_rows rows
  AssociationScores scores_;
};

}  // namespace signature_slam
