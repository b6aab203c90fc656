// The segmentation stage (segmentation.hpp) on simulated Kinect frames of touching objects with
// known labels: no segment holds the rows of two objects, each object is mostly one segment, and
// frames without usable points give no segments and no error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "common/test_data.hpp"
#include "segmentation/cells.hpp"
#include "signature_slam/eval/scene_evaluation.hpp"
#include "signature_slam/features/features.hpp"
#include "signature_slam/io/pcd_io.hpp"
#include "signature_slam/segmentation/segmentation.hpp"
#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

SceneObject box(std::uint32_t id, const Eigen::Vector3d& centre, const Eigen::Vector3d& half,
                const Rgb& colour) {
  SceneObject o;
  o.id = id;
  o.kind = ShapeKind::kBox;
  o.centre = centre;
  o.half_extents = half;
  o.colour = colour;
  return o;
}

SceneObject cylinder(std::uint32_t id, const Eigen::Vector3d& centre, double radius,
                     double half_height, const Rgb& colour) {
  SceneObject o = box(id, centre, Eigen::Vector3d(radius, radius, half_height), colour);
  o.kind = ShapeKind::kCylinder;
  return o;
}

// A Kinect `height` above the floor at the origin, looking along +x, pitched down by `tilt`.
Eigen::Isometry3d camera_pose(double height, double tilt) {
  const Eigen::Vector3d forward(std::cos(tilt), 0.0, -std::sin(tilt));
  const Eigen::Vector3d right(0.0, -1.0, 0.0);
  Eigen::Isometry3d T_map_camera = Eigen::Isometry3d::Identity();
  T_map_camera.linear().col(0) = right;
  T_map_camera.linear().col(1) = forward.cross(right);
  T_map_camera.linear().col(2) = forward;
  T_map_camera.translation() = Eigen::Vector3d(0.0, 0.0, height);
  return T_map_camera;
}

// A room with `objects` on its floor, seen from camera_pose(height, tilt) (by default a table-top
// view, objects 0.8-1 m away).
RawCloud render(const std::vector<SceneObject>& objects, bool organised = true, double height = 0.6,
                std::uint64_t seed = 3, double tilt = 35.0 * M_PI / 180.0, double room = 3.0) {
  Scene scene({150, 120, 90}, {205, 200, 185}, {235, 235, 235});
  scene.add_room(
      Eigen::AlignedBox3d(Eigen::Vector3d(-room, -room, 0), Eigen::Vector3d(room, room, 3)));
  for (const SceneObject& o : objects) scene.add_object(o);
  SimulatorConfig cfg;
  const DepthCamera camera(cfg);
  Rng rng(seed);
  RawCloud cloud = camera.render(scene, camera_pose(height, tilt), rng);
  if (!organised) {
    cloud.height = 1;
    cloud.width = static_cast<std::uint32_t>(cloud.size());
  }
  return cloud;
}

struct Segmented {
  FeatureResult features;
  SegmentationStats stats;
  std::vector<std::uint32_t> object_of_row;  // majority label of each row's raw points
};

Segmented segment(const RawCloud& cloud, const SegmentationConfig& config = {}) {
  const FeaturesConfig fc;
  Segmented out;
  out.features = FeatureExtractor(fc).extract(cloud, Eigen::Isometry3d::Identity());
  out.stats = Segmenter(config, fc.leaf).segment(cloud, out.features);
  std::vector<std::map<std::uint32_t, int>> votes(out.features.obs.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t row = out.features.point_of_raw[i];
    if (row >= 0 && !cloud.labels.empty()) ++votes[static_cast<std::size_t>(row)][cloud.labels[i]];
  }
  for (const auto& v : votes) {
    if (v.empty()) continue;
    out.object_of_row.push_back(
        std::max_element(v.begin(), v.end(), [](const auto& a, const auto& b) {
          return a.second < b.second;
        })->first);
  }
  return out;
}

// No segment holds rows of two objects (label 0, the floor, aside), and each object is at most
// one segment per face it shows (a box shows up to three, a cylinder two): at most 3 segments
// hold 5 % or more of its rows.
void expect_objects_apart(const Segmented& s, const std::vector<SceneObject>& objects) {
  const std::vector<std::int32_t>& segment = s.features.obs.segment;
  ASSERT_EQ(segment.size(), s.features.obs.size());
  std::map<std::int32_t, std::set<std::uint32_t>> objects_of;
  std::map<std::uint32_t, std::map<std::int32_t, int>> segments_of;
  for (std::size_t r = 0; r < segment.size(); ++r) {
    if (s.object_of_row[r] == 0) continue;
    objects_of[segment[r]].insert(s.object_of_row[r]);
    ++segments_of[s.object_of_row[r]][segment[r]];
  }
  for (const auto& [seg, labels] : objects_of) EXPECT_EQ(labels.size(), 1u) << "segment " << seg;
  for (const SceneObject& o : objects) {
    const auto it = segments_of.find(o.id);
    ASSERT_NE(it, segments_of.end()) << "object " << o.id << " not seen";
    int total = 0;
    for (const auto& entry : it->second) total += entry.second;
    int large = 0;
    for (const auto& entry : it->second) large += entry.second >= 0.05 * total ? 1 : 0;
    EXPECT_LE(large, 3) << "object " << o.id << ": " << it->second.size() << " segments";
  }
}

const Rgb kRed{200, 30, 30}, kBlue{30, 40, 200}, kGreen{40, 180, 60}, kYellow{220, 200, 40};

std::vector<std::vector<SceneObject>> touching_scenes() {
  return {
      // Two boxes of different heights side by side, touching along a face, one set back.
      {box(1, {0.75, -0.1, 0.1}, {0.1, 0.1, 0.1}, kRed),
       box(2, {0.79, 0.1, 0.075}, {0.1, 0.1, 0.075}, kBlue)},
      // A small box standing on a larger one.
      {box(1, {0.75, 0.0, 0.075}, {0.15, 0.15, 0.075}, kGreen),
       box(2, {0.75, 0.0, 0.21}, {0.07, 0.07, 0.06}, kYellow)},
      // A cylinder against the side of a box.
      {cylinder(1, {0.75, -0.12, 0.12}, 0.06, 0.12, kYellow),
       box(2, {0.75, 0.06, 0.08}, {0.12, 0.12, 0.08}, kRed)},
      // A box in front of a taller box, touching it.
      {box(1, {0.85, 0.0, 0.15}, {0.08, 0.15, 0.15}, kBlue),
       box(2, {0.69, 0.0, 0.05}, {0.08, 0.1, 0.05}, kGreen)},
  };
}

TEST(Segmentation, NoSegmentHoldsTwoTouchingObjects) {
  for (const auto& objects : touching_scenes()) {
    const Segmented s = segment(render(objects));
    EXPECT_GT(s.stats.fine_voxels, 0u);
    expect_objects_apart(s, objects);
  }
}

TEST(Segmentation, UnorganisedCloudsToo) {
  for (const auto& objects : touching_scenes()) {
    const Segmented s = segment(render(objects, false));
    expect_objects_apart(s, objects);
  }
}

// A robot's view of the room (the simulator's Kinect, 0.5 m up, pitched down 0.1 rad): 2.4 m away
// every cell is a whole voxel and the top of a cylinder, 0.14 m below the camera, is seen at a
// grazing angle; every window along its rim blends the two faces into a strip of fragments two
// cells wide. The top still joins the side across it (convex): most of the top's rows (their raw
// points at its height) lie in the segment of most of the side's, and the box beside it stays
// apart (each seed a different noise draw).
TEST(Segmentation, FacesJoinAcrossAStripOfFragmentsFarAway) {
  const double top = 0.36;
  const std::vector<SceneObject> objects = {
      cylinder(1, {2.34, 0.57, 0.5 * top}, 0.2, 0.5 * top, kYellow),
      box(2, {2.3, -0.1, 0.15}, {0.15, 0.25, 0.15}, kRed)};
  const Eigen::Isometry3d T_map_camera = camera_pose(0.5, 0.1);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const RawCloud cloud = render(objects, true, 0.5, seed, 0.1);
    const Segmented s = segment(cloud);
    EXPECT_GT(s.stats.fragment_cells, 0u);
    expect_objects_apart(s, objects);
    std::vector<int> on_top(s.object_of_row.size(), 0), points(s.object_of_row.size(), 0);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const std::int32_t row = s.features.point_of_raw[i];
      if (row < 0) continue;
      const Eigen::Vector3f p(&cloud.xyz[3 * i]);
      ++points[static_cast<std::size_t>(row)];
      on_top[static_cast<std::size_t>(row)] += (T_map_camera * p.cast<double>()).z() > top - 0.005;
    }
    std::map<std::int32_t, int> side_rows, top_rows;
    for (std::size_t r = 0; r < s.object_of_row.size(); ++r) {
      if (s.object_of_row[r] != 1) continue;
      ++(2 * on_top[r] > points[r] ? top_rows : side_rows)[s.features.obs.segment[r]];
    }
    ASSERT_FALSE(side_rows.empty());
    const std::int32_t side =
        std::max_element(side_rows.begin(), side_rows.end(), [](auto& a, auto& b) {
          return a.second < b.second;
        })->first;
    int rows = 0;
    for (const auto& entry : top_rows) rows += entry.second;
    EXPECT_GT(rows, 20) << "seed " << seed;
    EXPECT_GT(2 * top_rows[side], rows) << "seed " << seed << ": " << top_rows[side] << " of "
                                        << rows << " rows of the top in the side's segment";
  }
}

// With a concavity tolerance that lets every crease join, the segments do cross the contacts
// between the objects: the tests above have power.
TEST(Segmentation, ToleratingEveryConcavityMergesTouchingObjects) {
  SegmentationConfig config;
  config.concavity_tolerance = 89.0;
  int merged = 0;
  for (const auto& objects : touching_scenes()) {
    const Segmented s = segment(render(objects), config);
    std::map<std::int32_t, std::set<std::uint32_t>> objects_of;
    for (std::size_t r = 0; r < s.object_of_row.size(); ++r)
      if (s.object_of_row[r] != 0) objects_of[s.features.obs.segment[r]].insert(s.object_of_row[r]);
    for (const auto& entry : objects_of) merged += entry.second.size() > 1 ? 1 : 0;
  }
  EXPECT_GT(merged, 0);
}

// The ten labelled mOSD scenes (real Kinect frames): no segment holds most of the rows of two
// objects' voxels (mOSD object level), and the segments are far fewer than the rows.
TEST(Segmentation, NoSegmentStraddlesTwoObjectsOnMosd) {
  const FeaturesConfig fc;
  for (const int scene : {0, 5, 10, 17, 21, 25, 29, 33, 38, 42}) {
    const RawCloud cloud = load_pcd(test::data_file("mosd/learn" + std::to_string(scene) + ".pcd"));
    FeatureResult features = FeatureExtractor(fc).extract(cloud, Eigen::Isometry3d::Identity());
    const SegmentationStats stats =
        Segmenter(SegmentationConfig{}, fc.leaf).segment(cloud, features);
    const std::vector<std::int64_t> object = object_of_rows(cloud, features, mosd_object_label);
    ASSERT_EQ(features.obs.segment.size(), object.size());
    // Rows per (segment, object); a segment "holds" an object with at least 10 % of its rows and
    // 3 rows (single rows on a contact are the voxel majority's, not the segment's, error).
    std::map<std::int32_t, std::map<std::int64_t, int>> rows_of;
    for (std::size_t r = 0; r < object.size(); ++r)
      if (object[r] >= 2) ++rows_of[features.obs.segment[r]][object[r]];
    int straddling = 0;
    for (const auto& [seg, objects] : rows_of) {
      int total = 0;
      for (const auto& entry : objects) total += entry.second;
      int held = 0;
      for (const auto& entry : objects) held += entry.second >= 3 && entry.second >= 0.1 * total;
      straddling += held > 1 ? 1 : 0;
    }
    EXPECT_EQ(straddling, 0) << "learn" << scene;
    EXPECT_LT(4 * stats.segments, features.obs.size()) << "learn" << scene;
  }
}

// The noise rule: sqrt(12) k z^2 / (w sqrt(N)) <= tolerance / (3 sqrt 2). At 0.9 m a 7.5 mm
// cell's window is well within it (every voxel of the box and the floor around it, nearer than
// 1.2 m, is split; the walls of the room, 3 m away, are not); at 4 m (sigma = 2.3 cm) no voxel
// is split: a box 4.2 m away in a room of 12 m whose walls and floor the plane removal takes.
TEST(Segmentation, VoxelsAreSplitOnlyWhereTheNoiseAllows) {
  const std::vector<SceneObject> near = {box(1, {0.75, 0.0, 0.1}, {0.1, 0.1, 0.1}, kRed)};
  const Segmented close_up = segment(render(near));
  std::size_t nearby = 0;
  for (std::size_t r = 0; r < close_up.features.obs.size(); ++r)
    nearby +=
        close_up.features.obs.positions.row(static_cast<Eigen::Index>(r)).norm() < 1.2 ? 1 : 0;
  EXPECT_GT(nearby, 0u);
  EXPECT_GE(close_up.stats.fine_voxels, nearby);
  EXPECT_LT(close_up.stats.fine_voxels, close_up.features.obs.size());
  const std::vector<SceneObject> far = {box(1, {4.2, 0.0, 0.3}, {0.3, 0.3, 0.3}, kRed)};
  const Segmented distant = segment(render(far, true, 2.5, 3, 35.0 * M_PI / 180.0, 6.0));
  ASSERT_GT(distant.features.obs.size(), 0u);
  EXPECT_EQ(distant.stats.fine_voxels, 0u);
  EXPECT_EQ(distant.stats.cells, distant.features.obs.size());
}

// The cell graph (cells.hpp) against its definition, pair by pair: two cells are neighbours when
// their closed boxes meet. A cell at position f (0 .. l - 1 per axis) of a voxel v split into l
// cells per edge spans [v + f / l, v + (f + 1) / l] leaves; on a grid of 12 units per leaf (the
// lcm of 1 .. 4) the ends are integers, so the check is exact. A long box reaching from 1 m to the
// wall 3 m away is split near and whole far, with cells of different sizes side by side.
TEST(Segmentation, CellNeighboursAreTheCellsWhoseBoxesMeet) {
  const RawCloud cloud = render({box(1, {2.0, 0.0, 0.1}, {1.0, 0.1, 0.1}, kRed)});
  const FeaturesConfig fc;
  const FeatureResult features = FeatureExtractor(fc).extract(cloud, Eigen::Isometry3d::Identity());
  segmentation::RowPoints points;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (features.point_of_raw[i] < 0) continue;
    points.raw.push_back(static_cast<std::uint32_t>(i));
    points.row.push_back(static_cast<std::uint32_t>(features.point_of_raw[i]));
  }
  const SegmentationConfig config;
  ASSERT_EQ(config.subdivision, 4);
  const double max_tilt = config.concavity_tolerance * M_PI / 180.0 / (3.0 * std::sqrt(2.0));
  const segmentation::Cells cells =
      segmentation::build_cells(cloud, points, features.obs.size(), fc.leaf, config.subdivision,
                                config.depth_noise, max_tilt);
  constexpr std::int64_t kUnits = 12;
  const float inv_leaf = 1.0f / static_cast<float>(fc.leaf);
  const std::size_t n = cells.count();
  std::vector<std::array<std::int64_t, 3>> low(n);
  std::vector<std::int64_t> edge(n, 0);
  std::set<std::int64_t> levels;
  for (std::size_t k = 0; k < points.raw.size(); ++k) {
    const std::uint32_t c = cells.of_point[k];
    const auto l = static_cast<std::int64_t>(std::lround(fc.leaf / cells.size[c]));
    const float* p = &cloud.xyz[3 * static_cast<std::size_t>(points.raw[k])];
    std::array<std::int64_t, 3> a{};
    for (int d = 0; d < 3; ++d) {
      const auto v = static_cast<std::int64_t>(std::floor(p[d] * inv_leaf));
      const auto f =
          static_cast<std::int64_t>(std::floor(p[d] * (inv_leaf * static_cast<float>(l))));
      a[d] = kUnits * v + kUnits / l * std::clamp<std::int64_t>(f - l * v, 0, l - 1);
    }
    if (edge[c] == 0) {
      low[c] = a;
      edge[c] = kUnits / l;
      levels.insert(l);
    }
    ASSERT_EQ(low[c], a) << "cell " << c << ": its points lie in one box";
  }
  ASSERT_TRUE(levels.count(1) == 1 && levels.size() >= 2)
      << "the scene mixes split and whole voxels";
  std::size_t across_levels = 0;
  for (std::size_t a = 0; a < n; ++a) {
    std::set<std::uint32_t> expected;
    for (std::size_t b = 0; b < n; ++b) {
      bool meet = b != a;
      for (int d = 0; d < 3 && meet; ++d) {
        meet = low[a][d] <= low[b][d] + edge[b] && low[b][d] <= low[a][d] + edge[a];
      }
      if (meet) expected.insert(static_cast<std::uint32_t>(b));
      if (meet && edge[a] != edge[b]) ++across_levels;
    }
    const std::set<std::uint32_t> found(cells.index.begin() + cells.begin[a],
                                        cells.index.begin() + cells.begin[a + 1]);
    ASSERT_EQ(found, expected) << "cell " << a;
    ASSERT_EQ(found.size(), cells.begin[a + 1] - cells.begin[a]) << "cell " << a << ": no repeats";
  }
  EXPECT_GT(across_levels, 0u);
}

TEST(Segmentation, SegmentsAreNumberedFromZeroInRowOrder) {
  const Segmented s = segment(render(touching_scenes()[0]));
  std::int32_t next = 0;
  for (const std::int32_t seg : s.features.obs.segment) {
    ASSERT_LE(seg, next);
    if (seg == next) ++next;
  }
  EXPECT_EQ(static_cast<std::size_t>(next), s.stats.segments);
}

TEST(Segmentation, DisabledLeavesEveryRowAlone) {
  SegmentationConfig config;
  config.enabled = false;
  const Segmented s = segment(render(touching_scenes()[0]), config);
  EXPECT_GT(s.features.obs.size(), 0u);
  EXPECT_TRUE(s.features.obs.segment.empty());
  EXPECT_EQ(s.stats.segments, 0u);
}

// Frames the feature stage leaves empty (all NaN, one point), and one that is a single plane.
TEST(Segmentation, EmptyFramesGiveNoSegmentsAndNoError) {
  RawCloud nan_cloud;
  nan_cloud.width = 4;
  nan_cloud.height = 2;
  nan_cloud.xyz.assign(3 * 8, std::nanf(""));
  RawCloud one_point;
  one_point.width = one_point.height = 1;
  one_point.xyz = {0.1f, 0.0f, 1.0f};
  one_point.rgb = {10, 20, 30};
  RawCloud plane;  // a wall 1 m ahead filling the view: all of it one plane
  plane.width = 120;
  plane.height = 90;
  for (std::uint32_t v = 0; v < plane.height; ++v) {
    for (std::uint32_t u = 0; u < plane.width; ++u) {
      plane.xyz.insert(plane.xyz.end(), {0.005f * (static_cast<float>(u) - 60.0f),
                                         0.005f * (static_cast<float>(v) - 45.0f), 1.0f});
      plane.rgb.insert(plane.rgb.end(), {100, 100, 100});
    }
  }
  for (const RawCloud* cloud : {&nan_cloud, &one_point}) {
    Segmented s;
    EXPECT_NO_THROW(s = segment(*cloud));
    EXPECT_EQ(s.features.obs.size(), 0u);
    EXPECT_TRUE(s.features.obs.segment.empty());
    EXPECT_EQ(s.stats.segments, 0u);
  }
  // The feature stage keeps the wall's voxels (no support plane below them): one surface, one
  // segment.
  Segmented wall;
  EXPECT_NO_THROW(wall = segment(plane));
  EXPECT_EQ(wall.features.obs.segment.size(), wall.features.obs.size());
  EXPECT_EQ(wall.stats.segments, wall.features.obs.size() > 0 ? 1u : 0u);
}

TEST(Segmentation, RefusesFeaturesOfAnotherCloud) {
  const RawCloud cloud = render(touching_scenes()[0]);
  FeatureResult features =
      FeatureExtractor(FeaturesConfig{}).extract(cloud, Eigen::Isometry3d::Identity());
  RawCloud other = cloud;
  other.xyz.resize(other.xyz.size() - 3);
  other.labels.clear();
  other.rgb.clear();
  other.width = static_cast<std::uint32_t>(other.xyz.size() / 3);
  other.height = 1;
  const Segmenter segmenter(SegmentationConfig{}, 0.03);
  EXPECT_THROW(segmenter.segment(other, features), std::invalid_argument);
  features.point_of_raw[0] = static_cast<std::int32_t>(features.obs.size());
  EXPECT_THROW(segmenter.segment(cloud, features), std::invalid_argument);
}

TEST(Segmentation, RefusesParametersOutOfRangeByName) {
  const auto refused = [](auto change, const std::string& name) {
    SegmentationConfig config;
    change(config);
    try {
      Segmenter(config, 0.03);
      ADD_FAILURE() << name << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  refused([](SegmentationConfig& c) { c.concavity_tolerance = 0.0; },
          "segmentation/concavity_tolerance");
  refused([](SegmentationConfig& c) { c.concavity_tolerance = 95.0; },
          "segmentation/concavity_tolerance");
  refused([](SegmentationConfig& c) { c.smoothness = -0.1; }, "segmentation/smoothness");
  refused([](SegmentationConfig& c) { c.smoothness = std::nan(""); }, "segmentation/smoothness");
  refused([](SegmentationConfig& c) { c.subdivision = 0; }, "segmentation/subdivision");
  refused([](SegmentationConfig& c) { c.subdivision = 9; }, "segmentation/subdivision");
  refused([](SegmentationConfig& c) { c.depth_noise = -1e-3; }, "segmentation/depth_noise");
  EXPECT_THROW(Segmenter(SegmentationConfig{}, 0.0), ConfigError);
}

}  // namespace
}  // namespace signature_slam
