// The clusters of fixed frames against data/fixtures/clusters.txt, recorded from an earlier
// commit: a speed change that keeps the algorithm must keep every output row in the same
// cluster. Cases: features + one sampler step on two simulated 640x480 room frames and on the
// milk scene, and three consecutive room frames through the whole pipeline (EKF included).
//
// A change that alters the algorithm on purpose regenerates the file in the same commit, and its
// message says why:
//     SIGNATURE_SLAM_UPDATE_FIXTURES=1 build/core/test_cluster_fixture
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/test_data.hpp"
#include "signature_slam/io/pcd_io.hpp"
#include "signature_slam/pipeline/pipeline.hpp"
#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

const std::string kFixture = std::string(SIGNATURE_SLAM_FIXTURE_DIR) + "/clusters.txt";

// One char per output row: its cluster, named in the order the rows first meet it; '.' for a
// row in no cluster.
std::string labels(std::size_t rows, const std::vector<ClusterSummary>& clusters) {
  static const std::string kNames =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  std::vector<std::int64_t> cluster_of(rows, -1);
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    for (const std::uint32_t row : clusters[c].point_indices) {
      cluster_of.at(row) = static_cast<std::int64_t>(c);
    }
  }
  std::map<std::int64_t, char> name;
  std::string out;
  for (const std::int64_t c : cluster_of) {
    if (c < 0) {
      out += '.';
      continue;
    }
    if (name.count(c) == 0) {
      if (name.size() == kNames.size()) throw std::runtime_error("more clusters than names");
      name[c] = kNames[name.size()];
    }
    out += name[c];
  }
  return out;
}

// The voxel of each row, hashed (FNV-1a): the rows themselves must not change either.
std::string voxel_hash(const Observations& obs) {
  std::uint64_t h = 14695981039346656037ull;
  for (const std::int64_t v : obs.voxel) {
    h = (h ^ static_cast<std::uint64_t>(v)) * 1099511628211ull;
  }
  std::ostringstream s;
  s << std::hex << h;
  return s.str();
}

std::string describe(const FeatureResult& features, const std::vector<ClusterSummary>& clusters) {
  std::ostringstream s;
  s << "voxels " << features.counts.voxels << " rows " << features.obs.size() << " voxel_hash "
    << voxel_hash(features.obs) << " clusters " << clusters.size() << '\n';
  const std::string l = labels(features.obs.size(), clusters);
  for (std::size_t i = 0; i < l.size(); i += 100) s << l.substr(i, 100) << '\n';
  return s.str();
}

// The room_loop sequence of scripts/benchmark.py (seed 11, 3 laps of 100 frames, 640x480).
SimulatorConfig room_loop() {
  SimulatorConfig config;
  config.layout = "one_room";
  config.laps = 3;
  config.frames_per_lap = 100;
  return config;
}
constexpr std::uint64_t kRoomSeed = 11;

std::vector<SimulatedFrame> room_frames(const std::vector<std::size_t>& wanted) {
  Rng rng(kRoomSeed);
  Simulator simulator(room_loop(), rng);
  std::vector<SimulatedFrame> out;
  SimulatedFrame frame;
  while (out.size() < wanted.size() && simulator.next(frame)) {
    for (const std::size_t w : wanted) {
      if (frame.index == w) out.push_back(frame);
    }
  }
  return out;
}

// Features and one sampler step at the defaults, pipeline seed 1, the sensor frame as map frame
// (as cluster_cloud does).
std::string one_step(const RawCloud& cloud) {
  const PipelineConfig config;
  const FeatureExtractor extractor(config.features);
  SmcSampler sampler(config.sampler);
  Rng rng(static_cast<Rng::result_type>(config.pipeline.seed));
  const FeatureResult features = extractor.extract(cloud, Eigen::Isometry3d::Identity());
  return describe(features, sampler.step(features.obs, rng).clusters);
}

// Frames 30, 31 and 32 of room_loop through Pipeline::process at the defaults, without the
// segmentation stage (recorded before it existed; with it the clusters change on purpose).
std::string pipeline_frames() {
  const std::vector<SimulatedFrame> frames = room_frames({30, 31, 32});
  PipelineConfig config;
  config.segmentation.enabled = false;
  Pipeline pipeline(config, kinect_mounting(room_loop()));
  std::ostringstream s;
  for (const SimulatedFrame& f : frames) {
    const FrameReport r = pipeline.process(f.cloud, f.T_odom_base);
    s << "frame " << f.index << " landmarks " << pipeline.map().size() << ' '
      << describe(r.features, r.clusters);
  }
  return s.str();
}

std::map<std::string, std::string> compute() {
  std::map<std::string, std::string> cases;
  const std::vector<SimulatedFrame> frames = room_frames({5, 35});
  cases["room_loop_frame_5"] = one_step(frames.at(0).cloud);
  cases["room_loop_frame_35"] = one_step(frames.at(1).cloud);
  cases["milk_scene"] =
      one_step(load_pcd(test::data_file("pcl/milk_cartoon_all_small_clorox.pcd")));
  cases["room_loop_pipeline_30_32"] = pipeline_frames();
  return cases;
}

// The file: "case NAME" lines, each followed by its description.
std::map<std::string, std::string> read_fixture() {
  std::ifstream in(kFixture);
  if (!in) throw std::runtime_error("cannot read " + kFixture);
  std::map<std::string, std::string> cases;
  std::string line, name;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("case ", 0) == 0) {
      name = line.substr(5);
      cases[name];
    } else {
      cases.at(name) += line + '\n';
    }
  }
  return cases;
}

void write_fixture(const std::map<std::string, std::string>& cases) {
  std::ofstream out(kFixture);
  out << "# The clusters of fixed frames (test/unit/pipeline/test_cluster_fixture.cpp): per case,\n"
         "# the voxel and row counts, a hash of the rows' voxels, then one char per row naming\n"
         "# its cluster. Regenerate: SIGNATURE_SLAM_UPDATE_FIXTURES=1 "
         "build/core/test_cluster_fixture\n";
  for (const auto& [name, text] : cases) out << "case " << name << '\n' << text;
  if (!out) throw std::runtime_error("cannot write " + kFixture);
}

// Rows whose char differs, for the failure message.
std::size_t differing(const std::string& a, const std::string& b) {
  std::size_t n = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) n += a[i] != b[i] ? 1 : 0;
  return n;
}

TEST(ClusterFixture, FixedFramesKeepTheirClusters) {
  const std::map<std::string, std::string> now = compute();
  const char* update = std::getenv("SIGNATURE_SLAM_UPDATE_FIXTURES");
  if (update != nullptr && std::string(update) == "1") {
    write_fixture(now);
    GTEST_SKIP() << "wrote " << kFixture;
  }
  const std::map<std::string, std::string> recorded = read_fixture();
  ASSERT_EQ(recorded.size(), now.size());
  for (const auto& [name, text] : now) {
    ASSERT_EQ(recorded.count(name), 1u) << name;
    EXPECT_TRUE(recorded.at(name) == text)
        << name << ": " << differing(recorded.at(name), text) << " chars differ\nrecorded:\n"
        << recorded.at(name).substr(0, 400) << "\nnow:\n"
        << text.substr(0, 400);
  }
}

}  // namespace
}  // namespace signature_slam
