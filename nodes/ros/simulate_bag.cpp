// simulate_bag: a seeded simulated Kinect sequence with known ground truth, as a bag.
#include <cstdio>

#include "cli.hpp"
#include "config_file.hpp"
#include "json.hpp"
#include "signature_slam/io/trajectory_io.hpp"
#include "signature_slam/ros/bag_writer.hpp"
#include "signature_slam/sim/simulator.hpp"

namespace {

using namespace signature_slam;

const char* const kDescription =
    "Simulates a Kinect 0.5 m above a robot driving a loop several times through a room with\n"
    "coloured objects (the 'simulator' section of the YAML file; see config/simulator.yaml), and\n"
    "writes the clouds (with a UINT32 'label' field: the object each point came from, 0 for floor\n"
    "and walls), the drifting odometry as tf odom -> base_link, and the camera mounting\n"
    "base_link -> camera on /tf_static. --images writes depth (32FC1, m), colour (rgb8) and\n"
    "camera_info in place of the clouds (no labels). The ground-truth trajectory of the base in\n"
    "the map frame goes to --groundtruth (default FILE.bag with .groundtruth.txt), TUM format.\n"
    "Stamps start at 1 s.";

constexpr StampNs kStart = 1'000'000'000;  // ns: tf treats a zero stamp as "latest"

struct Options {
  std::string out, config, groundtruth;
  unsigned long seed = 1;
  long frames = -1;
  bool images = false;
  std::string topic = "/camera/depth_registered/points";
  ros_glue::ImageTopics image_topics{"/camera/depth_registered/image_raw",
                                     "/camera/rgb/image_rect_color", "/camera/rgb/camera_info"};
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--out", o.out, "bag to write")->required();
  app.add_option("--config", o.config, "YAML file with a 'simulator' section");
  cli::number(app, "--seed", o.seed, "seed of the simulation");
  cli::number(app, "--frames", o.frames, "stop after this many frames (-1: all)");
  app.add_option("--groundtruth", o.groundtruth, "TUM ground truth to write");
  app.add_flag("--images", o.images, "depth + colour + camera_info in place of the clouds");
  app.add_option("--topic", o.topic, "cloud topic")->capture_default_str();
  app.add_option("--depth-topic", o.image_topics.depth, "with --images")->capture_default_str();
  app.add_option("--colour-topic", o.image_topics.colour, "with --images")->capture_default_str();
  app.add_option("--info-topic", o.image_topics.info, "with --images")->capture_default_str();
}

int run(const Options& o) {
  const Validated<SimulatorConfig> config =
      load_config<SimulatorConfig>(cli::config_source(o.config));
  const std::string truth_path = !o.groundtruth.empty()
                                     ? o.groundtruth
                                     : o.out.substr(0, o.out.rfind(".bag")) + ".groundtruth.txt";
  Rng rng(static_cast<Rng::result_type>(o.seed));
  Simulator simulator(config, rng);
  const Intrinsics k = scaled_intrinsics(config);
  const PinholeIntrinsics pinhole{k.fx, k.fy, k.cx, k.cy};
  ros_glue::BagWriter bag(o.out);
  Trajectory truth;
  SimulatedFrame frame;
  for (long i = 0; (o.frames < 0 || i < o.frames) && simulator.next(frame); ++i) {
    frame.cloud.stamp_ns += kStart;
    bag.write_transform("base_link", frame.cloud.frame_id, simulator.T_base_camera(),
                        frame.cloud.stamp_ns, true);
    bag.write_transform("odom", "base_link", frame.T_odom_base, frame.cloud.stamp_ns, false);
    if (o.images) {
      bag.write_images(o.image_topics, frame.cloud, pinhole);
    } else {
      bag.write_cloud(o.topic, frame.cloud);
    }
    truth.push_back({frame.cloud.stamp_ns, frame.T_map_base});
  }
  bag.close();
  write_tum(truth_path, truth);
  cli::print_line({{"bag", o.out},
                   {"frames", truth.size()},
                   {"groundtruth", truth_path},
                   {"objects", simulator.scene().objects().size()}});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "simulate_bag");
  Options options;
  add_options(app, options);
  return cli::run_tool(app, argc, argv, [&] { return run(options); });
}
