// process_bag: runs the pipeline over a recorded bag without a roscore (rosbag C++ API): the same
// SlamDriver as the node, then writes the map, the trajectory and per-frame statistics.
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "cli.hpp"
#include "json.hpp"
#include "signature_slam/common/stopwatch.hpp"
#include "signature_slam/common/yaml_params.hpp"
#include "signature_slam/eval/association_evaluation.hpp"
#include "signature_slam/ros/cloud_msg.hpp"
#include "signature_slam/ros/ros_config.hpp"
#include "signature_slam/ros/slam_driver.hpp"

namespace {

using namespace signature_slam;
using ros_glue::RosConfig;

const char* const kUsage =
    "usage: process_bag --bag FILE [--config YAML] [--cloud-topic T] [--map OUT.db]\n"
    "                   [--trajectory OUT.txt] [--odometry OUT.txt] [--stats OUT.json]\n"
    "  Runs the pipeline over every cloud of the bag (no roscore needed), with odometry and\n"
    "  camera extrinsics from the bag's /tf and /tf_static. --config reads every section of a\n"
    "  parameter file (config/default.yaml); --cloud-topic overrides ros/cloud_topic. Writes the\n"
    "  map (SQLite), the trajectory of the base in the map frame (TUM: t x y z qx qy qz qw), the\n"
    "  odometry's dead reckoning (T_odom_base, TUM) and per-frame statistics. The last line is "
    "one\n"
    "  JSON object with the run's figures; for clouds with a 'label' field (simulate_bag) it has\n"
    "  the association scores too (association_evaluation.hpp).\n";

struct Options {
  PipelineConfig pipeline;
  RosConfig ros;
};

Options read_options(const cli::Args& args) {
  Options options;
  if (args.has("config")) {
    const YamlParamSource source = YamlParamSource::from_file(args.get("config"));
    ros_glue::require_known_sections(source.sections(), "", args.get("config"));
    options.pipeline = load_pipeline_config(source);
    load_config(source, options.ros);
  }
  if (args.has("cloud-topic")) options.ros.cloud_topic = args.get("cloud-topic");
  return options;
}

std::string topics_of(const rosbag::Bag& bag) {
  std::string out;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    if (out.find(c->topic + " ") == std::string::npos) out += c->topic + " (" + c->datatype + ") ";
  }
  return out.empty() ? "none" : out;
}

// Every transform of the bag, for lookups at any stamp of the recording. A bag without any is
// read on (a cloud whose frame is the base frame, without odometry, needs none), with a warning.
std::unique_ptr<tf2::BufferCore> read_tf(const rosbag::Bag& bag) {
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
  if (view.size() == 0) {
    std::fprintf(stderr,
                 "process_bag: warning: %s has no /tf or /tf_static messages: only clouds in the "
                 "base frame can be processed, and only without odometry\n",
                 bag.getFileName().c_str());
    return std::make_unique<tf2::BufferCore>();
  }
  // The cache must span the recording; tf2 holds at most 2^31 - 1 s.
  const std::uint64_t span_ns = view.getEndTime().toNSec() - view.getBeginTime().toNSec();
  const double cache_s = std::min(static_cast<double>(span_ns) * 1e-9 + 10.0, 2147483647.0);
  auto buffer = std::make_unique<tf2::BufferCore>(ros::Duration(cache_s));
  for (const rosbag::MessageInstance& m : view) {
    const auto msg = m.instantiate<tf2_msgs::TFMessage>();
    if (!msg) continue;
    for (const auto& transform : msg->transforms)
      buffer->setTransform(transform, "bag", m.getTopic() == "/tf_static");
  }
  return buffer;
}

void progress(std::size_t done, std::size_t total, double seconds, std::size_t landmarks) {
  if (isatty(STDERR_FILENO) == 0) return;
  const int width = 30;
  const int filled = total == 0 ? width : static_cast<int>(width * done / total);
  std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu frames  %.1f fps  %zu landmarks", filled,
               "##############################", width - filled, "", done, total,
               seconds > 0 ? static_cast<double>(done) / seconds : 0.0, landmarks);
  if (done == total) std::fputc('\n', stderr);
}

// Clouds with ground-truth labels (simulated bags) are scored for association as they pass.
void run_bag(const rosbag::Bag& bag, const std::string& topic, ros_glue::SlamDriver& driver,
             std::optional<AssociationScorer>& scorer) {
  const auto tf = read_tf(bag);
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  const Stopwatch clock;
  std::size_t done = 0;
  for (const rosbag::MessageInstance& m : view) {
    ++done;
    const auto msg = m.instantiate<sensor_msgs::PointCloud2>();
    std::string why;
    try {
      if (!msg) throw std::invalid_argument("not a sensor_msgs/PointCloud2 message");
      const RawCloud cloud = ros_glue::from_message(*msg);
      const auto report = driver.process(cloud, m.size(), *tf, why);
      if (!report) {
        std::fprintf(stderr, "process_bag: frame %zu skipped: %s\n", done, why.c_str());
      } else if (!cloud.labels.empty()) {
        if (!scorer) scorer.emplace();
        scorer->add(cloud, *report);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "process_bag: frame %zu skipped: %s\n", done, e.what());
    }
    const Pipeline* p = driver.pipeline();
    progress(done, view.size(), clock.ms() / 1e3, p == nullptr ? 0 : p->map().size());
  }
}

void write_stats(const std::string& path, const RunStatistics& stats) {
  std::ofstream out(path);
  out << "[\n";
  for (std::size_t i = 0; i < stats.frames().size(); ++i) {
    const FrameStats& f = stats.frames()[i];
    cli::JsonObject row, ms;
    for (const auto& [stage, value] : f.ms) ms.add(stage, value);
    row.add("stamp", static_cast<double>(f.stamp_ns) * 1e-9).add("input_points", f.input_points);
    row.add("output_points", f.output_points).add("clusters", f.clusters).add("mapped", f.mapped);
    row.add("new_landmarks", f.new_landmarks).add("matched", f.matched);
    row.add("absorbed", f.absorbed).add("gated", f.gated);
    row.add("landmarks", f.landmarks).add("raw_bytes", f.raw_bytes).add("ms", ms);
    out << "  " << row.str() << (i + 1 < stats.frames().size() ? ",\n" : "\n");
  }
  out << "]\n";
  if (!out) throw std::runtime_error(path + ": cannot write the statistics");
}

cli::JsonObject summary(const ros_glue::SlamDriver& driver, std::size_t map_bytes,
                        const std::optional<AssociationScorer>& scorer) {
  const RunStatistics& stats = driver.statistics();
  const std::size_t landmarks = driver.pipeline() ? driver.pipeline()->map().size() : 0;
  cli::JsonObject ms;
  for (const auto& [stage, p] : stats.stage_ms()) {
    cli::JsonObject q;
    ms.add(stage, q.add("median", p.median).add("p95", p.p95));
  }
  cli::JsonObject out;
  out.add("frames", stats.frames().size()).add("skipped_frames", driver.skipped());
  out.add("input_points_mean", stats.mean_input_points());
  out.add("downsampled_points_mean", stats.mean_output_points());
  out.add("clusters_per_frame", stats.mean_clusters()).add("landmarks", landmarks);
  out.add("map_bytes", map_bytes);
  out.add("bytes_per_landmark",
          landmarks ? static_cast<double>(map_bytes) / static_cast<double>(landmarks) : 0.0);
  out.add(
      "compression_ratio",
      map_bytes ? static_cast<double>(stats.raw_bytes()) / static_cast<double>(map_bytes) : 0.0);
  out.add("ms", ms);
  if (scorer) {
    const AssociationScores* a = &scorer->scores();
    cli::JsonObject scores;
    scores.add("precision", a->precision()).add("duplicates", a->duplicate_share());
    scores.add("revisits", a->revisits).add("duplicate_revisits", a->duplicate_revisits);
    scores.add("revisit_matches", a->revisit_matches).add("correct_matches", a->correct_matches);
    scores.add("objects", a->objects).add("object_landmarks", a->object_landmarks);
    out.add("association", scores);
  }
  return out;
}

int run(const cli::Args& args) {
  const Options options = read_options(args);
  rosbag::Bag bag;
  try {
    bag.open(args.require("bag"), rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(args.get("bag") + ": cannot read bag: " + e.what());
  }
  if (rosbag::View(bag, rosbag::TopicQuery(options.ros.cloud_topic)).size() == 0) {
    throw std::runtime_error(args.get("bag") + " has no messages on " + options.ros.cloud_topic +
                             "; its topics: " + topics_of(bag));
  }
  ros_glue::SlamDriver driver(
      options.pipeline, {options.ros.map_frame, options.ros.odom_frame, options.ros.base_frame});
  std::optional<AssociationScorer> scorer;
  run_bag(bag, options.ros.cloud_topic, driver, scorer);
  if (driver.pipeline() == nullptr) throw std::runtime_error("no frame could be processed");
  const std::string map_path =
      args.get("map", std::filesystem::temp_directory_path() /
                          ("process_bag_" + std::to_string(getpid()) + ".db"));
  driver.pipeline()->map().save(map_path);
  const std::size_t map_bytes = std::filesystem::file_size(map_path);
  if (!args.has("map")) std::filesystem::remove(map_path);
  if (args.has("trajectory")) write_tum(args.get("trajectory"), driver.trajectory());
  if (args.has("odometry")) write_tum(args.get("odometry"), driver.odometry());
  if (args.has("stats")) write_stats(args.get("stats"), driver.statistics());
  std::printf("%s\n", summary(driver, map_bytes, scorer).str().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run_tool("process_bag", [&] {
    const cli::Args args(argc, argv, {});
    if (args.help()) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    args.allow_only({"bag", "config", "cloud-topic", "map", "trajectory", "odometry", "stats"});
    return run(args);
  });
}
