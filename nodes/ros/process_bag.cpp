// process_bag: runs the pipeline over a recorded bag without a roscore (rosbag C++ API): the same
// SlamDriver as the node, then writes the map, the trajectory and per-frame statistics.
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "cli.hpp"
#include "config_file.hpp"
#include "json.hpp"
#include "pose_text.hpp"
#include "signature_slam/common/stopwatch.hpp"
#include "signature_slam/eval/association_evaluation.hpp"
#include "signature_slam/ros/cloud_msg.hpp"
#include "signature_slam/ros/rgbd_sync.hpp"
#include "signature_slam/ros/ros_config.hpp"
#include "signature_slam/ros/slam_driver.hpp"

namespace {

using namespace signature_slam;
using ros_glue::RosConfig;

const char* const kDescription =
    "Runs the pipeline over every cloud of a bag (no roscore needed), with odometry and camera\n"
    "extrinsics from the bag's /tf and /tf_static. --config reads every section of a parameter\n"
    "file (config/default.yaml); the options below override its ros/ values. Writes the map\n"
    "(SQLite), the trajectory of the base in the map frame (TUM: t x y z qx qy qz qw), the\n"
    "odometry's dead reckoning (T_odom_base, TUM) and per-frame statistics (JSON). The last line\n"
    "is one JSON object with the run's figures; for clouds with a 'label' field (simulate_bag) it\n"
    "has the association scores too (association_evaluation.hpp).\n"
    "Sessions: --load-map starts from a stored map, as ros/map_path does in the node (that file\n"
    "is never written; --map writes the result). With a map the session first finds the robot\n"
    "in it (pipeline/start relocalize; --start origin: the map's origin is the start), or starts\n"
    "at --pose (map frame) with the standard deviations --pose-std. --mode localization\n"
    "(ros/mode) matches landmarks without changing the map. Frames before the robot is found\n"
    "have no pose and are not in the trajectory.";

struct Options {
  std::string bag, config, input, map, trajectory, odometry, stats;
  std::string load_map, mode, start, pose;
  std::string pose_std = "0.1,0.05";  // m, rad
  // Topics override the YAML's when given (an empty colour topic means none).
  std::map<std::string, std::string> topics;
  std::map<std::string, CLI::Option*> given;
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--bag", o.bag, "bag to read")->required();
  app.add_option("--config", o.config, "YAML parameter file (every section)");
  app.add_option("--input", o.input, "cloud or images (overrides ros/input)")
      ->check(CLI::IsMember({"cloud", "images"}));
  for (const char* name : {"cloud", "depth", "colour", "info"}) {
    const std::string key = std::string(name) + "_topic";
    o.given[key] =
        app.add_option("--" + std::string(name) + "-topic", o.topics[key],
                       "overrides ros/" + key + (key == "colour_topic" ? " (\"\": none)" : ""));
  }
  app.add_option("--map", o.map, "map to write (SQLite)");
  app.add_option("--trajectory", o.trajectory, "TUM trajectory of the base in the map frame");
  app.add_option("--odometry", o.odometry, "TUM dead reckoning of the odometry (T_odom_base)");
  app.add_option("--stats", o.stats, "per-frame statistics (JSON array)");
  app.add_option("--load-map", o.load_map, "stored map to start from (SQLite; never written)");
  app.add_option("--mode", o.mode, "mapping or localization (overrides ros/mode)")
      ->check(CLI::IsMember({"mapping", "localization"}));
  app.add_option("--start", o.start, "relocalize or origin (overrides pipeline/start)")
      ->check(CLI::IsMember({"relocalize", "origin"}));
  app.add_option("--pose", o.pose, "start pose in the map frame: X,Y,YAW or X,Y,Z,QX,QY,QZ,QW");
  app.add_option("--pose-std", o.pose_std, "std of --pose: M,RAD")->capture_default_str();
}

struct Settings {
  Validated<PipelineConfig> pipeline;
  Validated<RosConfig> ros;
};

Settings read_settings(const Options& o) {
  const YamlParamSource source = cli::config_source(o.config);
  ros_glue::require_known_sections(source.sections(), "", o.config);
  RosConfig ros;
  fill_config(source, ros);
  if (!o.input.empty()) ros.input = o.input;
  const auto topic = [&](const std::string& key, std::string& value) {
    if (o.given.at(key)->count() > 0) value = o.topics.at(key);
  };
  topic("cloud_topic", ros.cloud_topic);
  topic("depth_topic", ros.depth_topic);
  topic("colour_topic", ros.colour_topic);
  topic("info_topic", ros.info_topic);
  if (!o.mode.empty()) ros.mode = o.mode;
  PipelineConfig pipeline = *load_pipeline_config(source);
  if (!o.start.empty()) pipeline.pipeline.start = o.start;
  return Settings{pipeline, ros};
}

// --pose with --pose-std as its covariance in map axes.
std::pair<Eigen::Isometry3d, Eigen::Matrix<double, 6, 6>> start_pose(const Options& o) {
  const Eigen::Isometry3d T = cli::parse_pose("--pose", o.pose);
  const std::vector<double> sd = cli::numbers("--pose-std", o.pose_std);
  if (sd.size() != 2 || sd[0] < 0.0 || sd[1] < 0.0)
    throw std::invalid_argument("--pose-std takes M,RAD, both >= 0");
  Eigen::Matrix<double, 6, 1> variance;
  variance << sd[0] * sd[0], sd[0] * sd[0], sd[0] * sd[0], sd[1] * sd[1], sd[1] * sd[1],
      sd[1] * sd[1];
  return {T, variance.asDiagonal()};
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

// Runs the driver on each frame of a bag; clouds with ground-truth labels (simulated bags) are
// scored for association as they pass.
class BagRun {
 public:
  BagRun(const rosbag::Bag& bag, ros_glue::SlamDriver& driver)
      : tf_(read_tf(bag)), driver_(driver) {}

  void frame(const RawCloud& cloud, std::size_t bytes) {
    std::string why;
    const auto report = driver_.process(cloud, bytes, *tf_, why);
    if (!report) {
      skipped(why);
    } else if (!cloud.labels.empty()) {
      if (!scorer_) {
        scorer_.emplace(
            AssociationScorer::kVisitGapS,
            static_cast<std::size_t>(driver_.pipeline()->config().pipeline.min_landmark_points));
      }
      scorer_->add(cloud, *report);
    }
  }
  void skipped(const std::string& why) const {
    std::fprintf(stderr, "process_bag: frame %zu skipped: %s\n", index_, why.c_str());
  }
  // Counts an input message (a cloud, or a depth image) and shows the progress.
  void next(std::size_t total) {
    ++index_;
    const Pipeline* p = driver_.pipeline();
    progress(index_, total, clock_.ms() / 1e3, p == nullptr ? 0 : p->map().size());
  }
  const std::optional<AssociationScorer>& scorer() const { return scorer_; }

 private:
  std::unique_ptr<tf2::BufferCore> tf_;
  ros_glue::SlamDriver& driver_;
  std::optional<AssociationScorer> scorer_;
  std::size_t index_ = 0;
  const Stopwatch clock_;
};

void run_clouds(const rosbag::Bag& bag, const RosConfig& ros, BagRun& run) {
  rosbag::View view(bag, rosbag::TopicQuery(ros.cloud_topic));
  for (const rosbag::MessageInstance& m : view) {
    try {
      const auto msg = m.instantiate<sensor_msgs::PointCloud2>();
      if (!msg) throw std::invalid_argument("not a sensor_msgs/PointCloud2 message");
      run.frame(ros_glue::from_message(*msg), m.size());
    } catch (const std::exception& e) {
      run.skipped(e.what());
    }
    run.next(view.size());
  }
}

template <class M>
boost::shared_ptr<M const> instance(const rosbag::MessageInstance& m) {
  const auto msg = m.instantiate<M>();
  if (!msg) {
    throw std::invalid_argument("message on " + m.getTopic() + " is a " + m.getDataType() +
                                ", not a " + ros::message_traits::DataType<M>::value());
  }
  return msg;
}

// Depth, colour and camera_info through the node's pairing (RgbdSync), in the bag's order.
void run_images(const rosbag::Bag& bag, const RosConfig& ros, BagRun& run) {
  ros_glue::RgbdSync sync(
      !ros.colour_topic.empty(), ros.sync_queue, ros.sync_slop,
      [&](const sensor_msgs::ImageConstPtr& depth, const sensor_msgs::ImageConstPtr& colour,
          const sensor_msgs::CameraInfoConstPtr& info) {
        const std::size_t bytes = depth->data.size() + (colour ? colour->data.size() : 0);
        try {
          run.frame(ros_glue::from_images(*depth, colour.get(), *info), bytes);
        } catch (const std::exception& e) {
          run.skipped(e.what());
        }
      });
  std::vector<std::string> topics{ros.depth_topic, ros.info_topic};
  if (sync.with_colour()) topics.push_back(ros.colour_topic);
  rosbag::View view(bag, rosbag::TopicQuery(topics));
  const std::size_t depth_images = rosbag::View(bag, rosbag::TopicQuery(ros.depth_topic)).size();
  for (const rosbag::MessageInstance& m : view) {
    try {
      if (m.getTopic() == ros.depth_topic) {
        run.next(depth_images);
        sync.add_depth(instance<sensor_msgs::Image>(m));
      } else if (m.getTopic() == ros.info_topic) {
        sync.add_info(instance<sensor_msgs::CameraInfo>(m));
      } else {
        sync.add_colour(instance<sensor_msgs::Image>(m));
      }
    } catch (const std::exception& e) {
      run.skipped(e.what());
    }
  }
}

void write_stats(const std::string& path, const RunStatistics& stats) {
  std::ofstream out(path);
  out << "[\n";
  for (const FrameStats& f : stats.frames()) {
    cli::Json row;
    row["stamp"] = static_cast<double>(f.stamp_ns) * 1e-9;
    row["stamp_ns"] = f.stamp_ns;
    row["input_points"] = f.input_points;
    row["output_points"] = f.output_points;
    row["clusters"] = f.clusters;
    row["mapped"] = f.mapped;
    row["new_landmarks"] = f.new_landmarks;
    row["matched"] = f.matched;
    row["absorbed"] = f.absorbed;
    row["gated"] = f.gated;
    row["unmatched"] = f.unmatched;
    row["localized"] = f.localized;
    row["relocalized"] = f.relocalized;
    row["lost"] = f.lost;
    row["search"] = f.search;
    row["landmarks"] = f.landmarks;
    row["raw_bytes"] = f.raw_bytes;
    row["ms"] = f.ms;
    out << "  " << row.dump() << (&f != &stats.frames().back() ? ",\n" : "\n");
  }
  out << "]\n";
  if (!out) throw std::runtime_error(path + ": cannot write the statistics");
}

cli::Json summary(const ros_glue::SlamDriver& driver, std::size_t map_bytes,
                  const std::optional<AssociationScorer>& scorer) {
  const RunStatistics& stats = driver.statistics();
  const std::size_t landmarks = driver.pipeline() ? driver.pipeline()->map().size() : 0;
  cli::Json ms = cli::Json::object();
  for (const auto& [stage, p] : stats.stage_ms())
    ms[stage] = {{"median", p.median}, {"p95", p.p95}};
  cli::Json out;
  out["frames"] = stats.frames().size();
  out["skipped_frames"] = driver.skipped();
  out["input_points_mean"] = stats.mean_input_points();
  out["downsampled_points_mean"] = stats.mean_output_points();
  out["clusters_per_frame"] = stats.mean_clusters();
  out["landmarks"] = landmarks;
  out["map_bytes"] = map_bytes;
  out["bytes_per_landmark"] =
      landmarks ? static_cast<double>(map_bytes) / static_cast<double>(landmarks) : 0.0;
  out["compression_ratio"] =
      map_bytes ? static_cast<double>(stats.raw_bytes()) / static_cast<double>(map_bytes) : 0.0;
  out["ms"] = ms;
  out["localized_frames"] = driver.trajectory().size();
  std::size_t relocalized = 0;
  cli::Json first = cli::Json::object();
  for (const ros_glue::TrackingEvent& e : driver.events()) {
    if (!e.relocalized) continue;
    if (relocalized++ == 0)
      first = {{"stamp", static_cast<double>(e.stamp_ns) * 1e-9}, {"message", e.message}};
  }
  out["relocalizations"] = relocalized;
  out["first_relocalization"] = first;
  out["tracking_lost"] = driver.events().size() - relocalized;
  if (scorer) {
    const AssociationScores& a = scorer->scores();
    out["association"] = {{"precision", a.precision()},
                          {"duplicates", a.duplicate_share()},
                          {"revisits", a.revisits},
                          {"duplicate_revisits", a.duplicate_revisits},
                          {"revisit_matches", a.revisit_matches},
                          {"correct_matches", a.correct_matches},
                          {"objects", a.objects},
                          {"objects_seen", a.objects_seen},
                          {"object_landmarks", a.object_landmarks}};
  }
  return out;
}

// The bag's first topic the input needs that has no message, if any.
std::optional<std::string> missing_topic(const rosbag::Bag& bag, const RosConfig& ros) {
  std::vector<std::string> needed{ros.cloud_topic};
  if (ros.input == "images") {
    needed = {ros.depth_topic, ros.info_topic};
    if (!ros.colour_topic.empty()) needed.push_back(ros.colour_topic);
  }
  for (const std::string& topic : needed)
    if (rosbag::View(bag, rosbag::TopicQuery(topic)).size() == 0) return topic;
  return std::nullopt;
}

int run(const Options& options) {
  const Settings settings = read_settings(options);
  rosbag::Bag bag;
  try {
    bag.open(options.bag, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(options.bag + ": cannot read bag: " + e.what());
  }
  if (const auto topic = missing_topic(bag, settings.ros)) {
    throw std::runtime_error(options.bag + " has no messages on " + *topic +
                             "; its topics: " + topics_of(bag));
  }
  if (settings.ros->mode == "localization" && !options.map.empty() && !options.load_map.empty() &&
      std::filesystem::weakly_canonical(options.map) ==
          std::filesystem::weakly_canonical(options.load_map)) {
    throw std::invalid_argument("--map: localization mode never writes the map it loaded");
  }
  MapStore initial;
  if (!options.load_map.empty()) initial = MapStore::load(options.load_map);
  ros_glue::SlamDriver driver(
      settings.pipeline,
      {settings.ros->map_frame, settings.ros->odom_frame, settings.ros->base_frame},
      std::move(initial), map_mode(settings.ros->mode, "ros/mode"));
  if (!options.pose.empty()) {
    const auto [T, covariance] = start_pose(options);
    driver.set_pose(T, covariance);
  }
  BagRun bag_run(bag, driver);
  if (settings.ros->input == "images") {
    run_images(bag, settings.ros, bag_run);
  } else {
    run_clouds(bag, settings.ros, bag_run);
  }
  if (driver.pipeline() == nullptr) throw std::runtime_error("no frame could be processed");
  const std::string map_path = !options.map.empty()
                                   ? options.map
                                   : (std::filesystem::temp_directory_path() /
                                      ("process_bag_" + std::to_string(getpid()) + ".db"))
                                         .string();
  driver.pipeline()->map().save(map_path);
  const std::size_t map_bytes = std::filesystem::file_size(map_path);
  if (options.map.empty()) std::filesystem::remove(map_path);
  if (!options.trajectory.empty()) write_tum(options.trajectory, driver.trajectory());
  if (!options.odometry.empty()) write_tum(options.odometry, driver.odometry());
  if (!options.stats.empty()) write_stats(options.stats, driver.statistics());
  cli::print_line(summary(driver, map_bytes, bag_run.scorer()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "process_bag");
  Options options;
  add_options(app, options);
  return cli::run_tool(app, argc, argv, [&] { return run(options); });
}
