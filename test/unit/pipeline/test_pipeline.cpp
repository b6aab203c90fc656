// The pipeline facade (docs/model.md section 8) on a short simulated sequence: deterministic for a
// seed, reports that agree with themselves, a pose that follows the truth, ids continuing after a
// map is saved and reloaded (lifelong), and frames without points handled.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "common/config_values.hpp"
#include "common/test_data.hpp"
#include "signature_slam/common/yaml_params.hpp"
#include "signature_slam/pipeline/pipeline.hpp"
#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

// Frames `first` .. first + count - 1 of the simulated loop.
std::vector<SimulatedFrame> frames(int count, int first = 0) {
  SimulatorConfig config;
  config.width = 160;
  config.height = 120;
  config.laps = 1;
  config.frames_per_lap = 100;  // 12.6 cm between frames on the default 2 m loop
  Rng rng(5);
  Simulator simulator(config, rng);
  std::vector<SimulatedFrame> out;
  SimulatedFrame frame;
  for (int k = 0; static_cast<int>(out.size()) < count && simulator.next(frame); ++k) {
    frame.cloud.stamp_ns += 1'000'000'000;
    if (k >= first) out.push_back(frame);
  }
  return out;
}

// The first frame with objects in view: the earlier ones see walls and floor only.
constexpr int kObjectsInView = 12;

Eigen::Isometry3d mounting() {
  SimulatorConfig config;
  return kinect_mounting(config);
}

// The defaults, with the floor and walls removed (four planes) and a smaller minimum cluster for
// the 160 x 120 images.
PipelineConfig config() {
  PipelineConfig c;
  c.features.plane_count = 4;
  c.pipeline.min_landmark_points = 10;
  return c;
}

TEST(Pipeline, SameSeedSameMapAndPoses) {
  const auto sequence = frames(8, kObjectsInView);
  Pipeline a(config(), mounting());
  Pipeline b(config(), mounting());
  for (const SimulatedFrame& f : sequence) {
    const FrameReport ra = a.process(f.cloud, f.T_odom_base);
    const FrameReport rb = b.process(f.cloud, f.T_odom_base);
    EXPECT_TRUE(ra.T_map_base.isApprox(rb.T_map_base, 0.0));
    EXPECT_EQ(ra.clusters.size(), rb.clusters.size());
  }
  const auto la = a.map().all();
  const auto lb = b.map().all();
  ASSERT_EQ(la.size(), lb.size());
  ASSERT_GT(la.size(), 0u);
  for (std::size_t i = 0; i < la.size(); ++i) {
    EXPECT_EQ(la[i].id, lb[i].id);
    EXPECT_EQ(la[i].mean, lb[i].mean);
  }
  EXPECT_EQ(a.frames(), sequence.size());
}

TEST(Pipeline, ReportsAreConsistentAndThePoseFollowsTheTruth) {
  const auto sequence = frames(8);
  Pipeline pipeline(config(), mounting());
  for (const SimulatedFrame& f : sequence) {
    const FrameReport r = pipeline.process(f.cloud, f.T_odom_base);
    ASSERT_EQ(r.decisions.size(), r.mapped.size());
    ASSERT_EQ(r.outcomes.size(), r.decisions.size());
    for (std::size_t i = 0; i < r.mapped.size(); ++i) {
      EXPECT_GE(r.clusters[r.mapped[i]].n_points, 10u);
      EXPECT_EQ(r.outcomes[i].landmark_id, r.decisions[i].landmark_id);
    }
    EXPECT_GE(r.ms.total, r.ms.features + r.ms.sampling);
    // The filter's map frame is the base's start pose: over this short stretch its estimate
    // stays within 10 cm of the ground truth relative to the start.
    const Eigen::Isometry3d truth = sequence.front().T_map_base.inverse() * f.T_map_base;
    EXPECT_LT((r.T_map_base.translation() - truth.translation()).norm(), 0.1);
  }
}

// An update moves every landmark correlated with the pose, seen in that frame or not (a closed
// loop corrects the whole loop); the map, where the next frame's candidates are searched, must
// hold the filter's estimate of each one after every frame.
TEST(Pipeline, TheMapHoldsTheFiltersEstimateOfEveryLandmarkInTheState) {
  Pipeline pipeline(config(), mounting());
  std::map<std::uint64_t, Eigen::Vector3d> before;
  std::size_t unseen_moved = 0;
  for (const SimulatedFrame& f : frames(40, kObjectsInView)) {
    const FrameReport r = pipeline.process(f.cloud, f.T_odom_base);
    std::set<std::uint64_t> seen;
    for (const MeasurementOutcome& o : r.outcomes) seen.insert(o.landmark_id);
    for (const std::uint64_t id : pipeline.filter().landmark_ids()) {
      const Eigen::Vector3d now = pipeline.filter().landmark_position(id);
      EXPECT_EQ(pipeline.map().get(id).mean, now.cast<float>()) << "landmark " << id;
      const auto it = before.find(id);
      if (it != before.end() && seen.count(id) == 0 && it->second != now) ++unseen_moved;
      before[id] = now;
    }
  }
  EXPECT_GT(unseen_moved, 0u);  // the sequence moved landmarks that were not seen
}

// The largest std of a covariance, from its eigenvalues.
double largest_std(const Eigen::Matrix3d& sigma) {
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(sigma).eigenvalues().maxCoeff());
}

TEST(Pipeline, WallsAndFloorAreNeverMapped) {
  // Without plane removal the floor and walls form clusters metres wide; none may be mapped, and
  // every cluster narrower than the limit with enough points must be.
  PipelineConfig c = config();
  c.features.plane_removal = false;
  c.pipeline.border_margin = 0;  // this test is about the std alone
  c.pipeline.min_outline_edge = 0.0;
  Pipeline pipeline(c, mounting());
  std::size_t wide = 0;
  for (const SimulatedFrame& f : frames(6)) {
    const FrameReport r = pipeline.process(f.cloud, f.T_odom_base);
    std::size_t next = 0;
    for (std::size_t i = 0; i < r.clusters.size(); ++i) {
      const bool is_mapped = next < r.mapped.size() && r.mapped[next] == i;
      if (is_mapped) ++next;
      const bool narrow = largest_std(r.clusters[i].sigma) <= c.pipeline.max_landmark_std;
      if (!narrow) ++wide;
      EXPECT_EQ(is_mapped, narrow && r.clusters[i].n_points >= 10u) << "cluster " << i;
    }
  }
  EXPECT_GT(wide, 0u);  // the room's structure was there to be refused
}

// Mapped clusters with a raw point within `margin` pixels of the image border.
std::size_t mapped_at_border(const SimulatedFrame& f, const FrameReport& r, std::uint32_t margin) {
  std::set<std::int32_t> border_rows;
  const RawCloud& c = f.cloud;
  for (std::uint32_t v = 0; v < c.height; ++v) {
    for (std::uint32_t u = 0; u < c.width; ++u) {
      const bool border =
          u < margin || v < margin || u + margin >= c.width || v + margin >= c.height;
      if (border) border_rows.insert(r.features.point_of_raw[v * c.width + u]);
    }
  }
  std::size_t n = 0;
  for (const std::size_t i : r.mapped) {
    const auto& rows = r.clusters[i].point_indices;
    n += std::any_of(rows.begin(), rows.end(), [&](std::uint32_t row) {
      return border_rows.count(static_cast<std::int32_t>(row)) > 0;
    });
  }
  return n;
}

TEST(Pipeline, ClustersCutByTheImageBorderAreNeverMapped) {
  // With the check off some mapped cluster reaches the border (so the check has work to do).
  PipelineConfig off = config();
  off.pipeline.border_margin = 0;
  Pipeline with(config(), mounting()), without(off, mounting());
  std::size_t cut_with = 0, cut_without = 0, mapped_with = 0;
  for (const SimulatedFrame& f : frames(8, kObjectsInView)) {
    const FrameReport a = with.process(f.cloud, f.T_odom_base);
    const FrameReport b = without.process(f.cloud, f.T_odom_base);
    cut_with += mapped_at_border(f, a, 8);
    cut_without += mapped_at_border(f, b, 8);
    mapped_with += a.mapped.size();
  }
  EXPECT_EQ(cut_with, 0u);
  EXPECT_GT(cut_without, 0u);
  EXPECT_GT(mapped_with, 0u);
}

// The object (simulator label, 0 for the room's structure) most of a cluster's raw points show.
std::uint32_t majority_label(const SimulatedFrame& f, const FrameReport& r, std::size_t cluster) {
  std::vector<bool> in(r.features.obs.size(), false);
  for (const std::uint32_t row : r.clusters[cluster].point_indices) in[row] = true;
  std::map<std::uint32_t, std::size_t> count;
  for (std::size_t i = 0; i < f.cloud.size(); ++i) {
    const std::int32_t row = r.features.point_of_raw[i];
    if (row >= 0 && in[static_cast<std::size_t>(row)]) ++count[f.cloud.labels[i]];
  }
  return std::max_element(count.begin(), count.end(),
                          [](const auto& a, const auto& b) { return a.second < b.second; })
      ->first;
}

TEST(Pipeline, PiecesOfTheRoomAreNotMappedObjectsAre) {
  // With the outline check off, pieces of walls and floor that plane removal left pass every
  // other test (so the check has work to do); with it none is mapped, and objects are mapped in
  // nearly every frame they were before (a heavily occluded view may be refused).
  PipelineConfig off = config();
  off.pipeline.min_outline_edge = 0.0;
  Pipeline with(config(), mounting()), without(off, mounting());
  std::size_t structure_with = 0, structure_without = 0, objects_with = 0, objects_without = 0;
  for (const SimulatedFrame& f : frames(60)) {
    const FrameReport a = with.process(f.cloud, f.T_odom_base);
    const FrameReport b = without.process(f.cloud, f.T_odom_base);
    for (const std::size_t i : a.mapped)
      (majority_label(f, a, i) == 0 ? structure_with : objects_with)++;
    for (const std::size_t i : b.mapped) {
      (majority_label(f, b, i) == 0 ? structure_without : objects_without)++;
    }
  }
  EXPECT_EQ(structure_with, 0u);
  EXPECT_GT(structure_without, 0u);
  EXPECT_GE(objects_with, objects_without * 9 / 10);
  EXPECT_GT(objects_with, 0u);
}

TEST(Pipeline, ReloadedMapContinuesItsIds) {
  const auto sequence = frames(4);
  Pipeline first(config(), mounting());
  for (const SimulatedFrame& f : sequence) first.process(f.cloud, f.T_odom_base);
  const std::string path = ::testing::TempDir() + "/pipeline_lifelong.db";
  first.map().save(path);
  PipelineConfig continued = config();
  continued.pipeline.start = "origin";  // the second session starts where the first did
  Pipeline second(continued, mounting(), MapStore::load(path));
  EXPECT_EQ(second.map().size(), first.map().size());
  for (const SimulatedFrame& f : sequence) second.process(f.cloud, f.T_odom_base);
  EXPECT_GE(second.map().next_id(), first.map().next_id());
  std::remove(path.c_str());
}

// Odometry whose wheels over-read by 5% (the filter models 5% per metre): every increment's
// translation scaled.
std::vector<Eigen::Isometry3d> over_reading(const std::vector<SimulatedFrame>& sequence) {
  std::vector<Eigen::Isometry3d> out{sequence.front().T_odom_base};
  for (std::size_t i = 1; i < sequence.size(); ++i) {
    Eigen::Isometry3d step = sequence[i - 1].T_odom_base.inverse() * sequence[i].T_odom_base;
    step.translation() *= 1.05;
    out.push_back(out.back() * step);
  }
  return out;
}

// Mean position error of a session with the over-reading odometry, against the truth.
double session_error(Pipeline& pipeline, const std::vector<SimulatedFrame>& sequence) {
  const std::vector<Eigen::Isometry3d> odometry = over_reading(sequence);
  double sum = 0.0;
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    const FrameReport r = pipeline.process(sequence[i].cloud, odometry[i]);
    const Eigen::Isometry3d truth = sequence.front().T_map_base.inverse() * sequence[i].T_map_base;
    sum += (r.T_map_base.translation() - truth.translation()).norm();
  }
  return sum / static_cast<double>(sequence.size());
}

TEST(Pipeline, ALoadedMapRelocalisesTheNextSession) {
  // Session 1 maps with the true odometry; session 2 drives the same stretch with wheels that
  // over-read. Matched against session 1's landmarks (which enter the filter at their stored
  // means) it stays nearer the truth than the same session mapping from scratch (measured: 8.3 cm
  // against 10.3 cm mean error; entering the old landmarks as new ones gives the same as alone).
  const auto sequence = frames(40);
  Pipeline first(config(), mounting());
  for (const SimulatedFrame& f : sequence) first.process(f.cloud, f.T_odom_base);
  const std::string path = ::testing::TempDir() + "/pipeline_relocalise.db";
  first.map().save(path);
  PipelineConfig continued = config();
  continued.pipeline.start = "origin";  // the second session starts where the first did
  Pipeline with_map(continued, mounting(), MapStore::load(path));
  Pipeline from_scratch(config(), mounting());
  const double relocalised = session_error(with_map, sequence);
  const double alone = session_error(from_scratch, sequence);
  EXPECT_LT(relocalised, 0.9 * alone) << relocalised << " vs " << alone;
  EXPECT_GT(with_map.filter().counters().reinserted, 0u);
  std::remove(path.c_str());
}

// Extrinsics set before the frames replace the constructor's: a pipeline made with the camera
// 0.3 m too high and then given the true mounting runs exactly as one made with it, and one left
// with the wrong mounting does not. A non-rigid transform is refused.
TEST(Pipeline, ExtrinsicsCanChangeBetweenFrames) {
  const auto sequence = frames(6, kObjectsInView);
  Eigen::Isometry3d wrong = mounting();
  wrong.translation().z() += 0.3;
  Pipeline right(config(), mounting());
  Pipeline corrected(config(), wrong);
  Pipeline stale(config(), wrong);
  double stale_gap = 0.0;
  for (const SimulatedFrame& f : sequence) {
    corrected.set_extrinsics(mounting());
    const FrameReport a = right.process(f.cloud, f.T_odom_base);
    const FrameReport b = corrected.process(f.cloud, f.T_odom_base);
    stale.process(f.cloud, f.T_odom_base);
    EXPECT_TRUE(a.T_map_base.isApprox(b.T_map_base, 0.0));
    EXPECT_EQ(a.decisions.size(), b.decisions.size());
  }
  const auto la = right.map().all();
  const auto lb = corrected.map().all();
  const auto ls = stale.map().all();
  ASSERT_EQ(la.size(), lb.size());
  ASSERT_GT(la.size(), 0u);
  for (std::size_t i = 0; i < la.size(); ++i) EXPECT_EQ(la[i].mean, lb[i].mean);
  for (std::size_t i = 0; i < std::min(la.size(), ls.size()); ++i)
    stale_gap = std::max(stale_gap, static_cast<double>((la[i].mean - ls[i].mean).norm()));
  EXPECT_GT(stale_gap, 0.2) << "the wrong mounting should put the landmarks 0.3 m too high";
  Eigen::Isometry3d skewed = mounting();
  skewed.linear()(0, 1) += 0.5;
  EXPECT_THROW(corrected.set_extrinsics(skewed), std::invalid_argument);
}

TEST(Pipeline, FramesWithoutPointsAndWithoutOdometry) {
  PipelineConfig c = config();
  c.pipeline.use_odometry = false;
  Pipeline pipeline(c, mounting());
  RawCloud empty;
  empty.width = 4;
  empty.height = 1;
  empty.xyz.assign(12, std::numeric_limits<float>::quiet_NaN());
  empty.stamp_ns = 1'000'000'000;
  const FrameReport r = pipeline.process(empty, Eigen::Isometry3d::Identity());
  EXPECT_TRUE(r.clusters.empty());
  EXPECT_TRUE(r.decisions.empty());
  EXPECT_EQ(pipeline.map().size(), 0u);
  c.pipeline.min_landmark_points = 0;
  EXPECT_THROW(Pipeline(c, mounting()), ConfigError);
}

// config/default.yaml lists every key of every pipeline section, in visit order, with the
// struct's default, and names no other section than those and "ros".
TEST(Pipeline, DefaultYamlListsEveryKeyWithItsDefault) {
  const auto yaml = YamlParamSource::from_file(test::repo_file("config/default.yaml"));
  const Validated<PipelineConfig> loaded = load_pipeline_config(yaml);
  const PipelineConfig defaults;
  EXPECT_EQ(yaml.keys("features"), field_names(defaults.features));
  EXPECT_EQ(yaml.keys("segmentation"), field_names(defaults.segmentation));
  EXPECT_EQ(yaml.keys("sampler"), field_names(defaults.sampler));
  EXPECT_EQ(yaml.keys("decision"), field_names(defaults.decision));
  EXPECT_EQ(yaml.keys("ekf"), field_names(defaults.ekf));
  EXPECT_EQ(yaml.keys("pipeline"), field_names(defaults.pipeline));
  EXPECT_EQ(test::field_values(loaded->features), test::field_values(defaults.features));
  EXPECT_EQ(test::field_values(loaded->segmentation), test::field_values(defaults.segmentation));
  EXPECT_EQ(test::field_values(loaded->sampler), test::field_values(defaults.sampler));
  EXPECT_EQ(test::field_values(loaded->pipeline), test::field_values(defaults.pipeline));
  std::vector<std::string> sections = PipelineConfig::sections();
  sections.push_back("ros");
  std::vector<std::string> present = yaml.sections();
  std::sort(sections.begin(), sections.end());
  std::sort(present.begin(), present.end());
  EXPECT_EQ(present, sections);
}

}  // namespace
}  // namespace signature_slam
