// simulate_bag: a seeded simulated Kinect sequence with known ground truth, as a bag.
#include <cstdio>

#include "cli.hpp"
#include "config_file.hpp"
#include "signature_slam/io/trajectory_io.hpp"
#include "signature_slam/ros/bag_writer.hpp"
#include "signature_slam/sim/simulator.hpp"

namespace {

using namespace signature_slam;

const char* const kUsage =
    "usage: simulate_bag --out FILE.bag [--config YAML] [--seed N] [--frames N]\n"
    "                    [--groundtruth FILE.txt] [--topic T]\n"
    "  Simulates a Kinect 0.5 m above a robot driving a loop several times through a room with\n"
    "  coloured objects (the 'simulator' section of the YAML file; see config/simulator.yaml),\n"
    "  and writes the clouds (with a UINT32 'label' field: the object each point came from, 0\n"
    "  for floor and walls), the drifting odometry as tf odom -> base_link, and the camera\n"
    "  mounting base_link -> camera on /tf_static. The ground-truth trajectory of the base in\n"
    "  the map frame goes to --groundtruth (default FILE.bag with .groundtruth.txt), TUM format.\n"
    "  --frames N stops after N frames. Stamps start at 1 s.\n";

constexpr StampNs kStart = 1'000'000'000;  // ns: tf treats a zero stamp as "latest"

int run(const cli::Args& args) {
  const Validated<SimulatorConfig> config = load_config<SimulatorConfig>(cli::config_source(args));
  const std::string out = args.require("out");
  const std::string truth_path =
      args.get("groundtruth", out.substr(0, out.rfind(".bag")) + ".groundtruth.txt");
  const long seed = std::stol(args.get("seed", "1"));
  const long limit = std::stol(args.get("frames", "-1"));
  const std::string topic = args.get("topic", "/camera/depth_registered/points");
  Rng rng(static_cast<Rng::result_type>(seed));
  Simulator simulator(config, rng);
  ros_glue::BagWriter bag(out);
  Trajectory truth;
  SimulatedFrame frame;
  for (long i = 0; (limit < 0 || i < limit) && simulator.next(frame); ++i) {
    frame.cloud.stamp_ns += kStart;
    bag.write_transform("base_link", frame.cloud.frame_id, simulator.T_base_camera(),
                        frame.cloud.stamp_ns, true);
    bag.write_transform("odom", "base_link", frame.T_odom_base, frame.cloud.stamp_ns, false);
    bag.write_cloud(topic, frame.cloud);
    truth.push_back({frame.cloud.stamp_ns, frame.T_map_base});
  }
  bag.close();
  write_tum(truth_path, truth);
  std::printf("{\"bag\": \"%s\", \"frames\": %zu, \"groundtruth\": \"%s\", \"objects\": %zu}\n",
              out.c_str(), truth.size(), truth_path.c_str(), simulator.scene().objects().size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run_tool("simulate_bag", [&] {
    const cli::Args args(argc, argv, {});
    if (args.help()) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    args.allow_only({"out", "config", "seed", "frames", "groundtruth", "topic"});
    return run(args);
  });
}
