// make_bag: builds a ROS bag from real recorded frames, for the node and process_bag.
#include <cstdio>

#include "cli.hpp"
#include "signature_slam/rgbd_sequence.hpp"
#include "signature_slam/ros/bag_writer.hpp"

namespace {

constexpr const char* kUsage = R"(usage: make_bag --slambook DIR --out FILE.bag [options]

Builds a bag from an RGB-D folder in the slambook layout (color/N.png, depth/N.pgm in mm,
pose.txt camera-to-world). Each frame becomes a PointCloud2 in the camera's optical frame; the
poses, relative to the first one, become odometry on /tf (odom -> base, the camera held by hand:
base = camera), with an identity base -> camera transform on /tf_static.

options:
  --out FILE.bag         bag to write (written to FILE.bag.tmp, renamed when complete)
  --slambook DIR         the RGB-D folder
  --rate HZ              frame rate of the stamps (default 1)
  --topic NAME           cloud topic (default /camera/depth_registered/points)
  --odom-frame NAME      default odom
  --base-frame NAME      default base_link
  --camera-frame NAME    default camera_rgb_optical_frame
)";

struct Frames {
  std::string topic, odom, base, camera;
};

signature_slam::StampNs stamp_of(std::size_t i, double rate) {
  // Bags start at t = 1 s: tf treats a zero stamp as "latest".
  return static_cast<signature_slam::StampNs>((1.0 + static_cast<double>(i) / rate) * 1e9);
}

int write_slambook(const signature_slam::cli::Args& args, const Frames& names) {
  const double rate = std::stod(args.get("rate", "1"));
  if (!(rate > 0.0)) throw std::invalid_argument("--rate must be > 0");
  const signature_slam::RgbdSequence sequence(args.require("slambook"));
  signature_slam::ros_glue::BagWriter bag(args.require("out"));
  const Eigen::Isometry3d T_world_odom = sequence.frame(0).T_world_camera;
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    signature_slam::RgbdFrame frame = sequence.frame(i);
    frame.cloud.stamp_ns = stamp_of(i, rate);
    frame.cloud.frame_id = names.camera;
    bag.write_transform(names.base, names.camera, Eigen::Isometry3d::Identity(),
                        frame.cloud.stamp_ns, true);
    bag.write_transform(names.odom, names.base, T_world_odom.inverse() * frame.T_world_camera,
                        frame.cloud.stamp_ns, false);
    bag.write_cloud(names.topic, frame.cloud);
  }
  bag.close();
  std::printf("{\"bag\": \"%s\", \"frames\": %zu}\n", args.get("out").c_str(), sequence.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return signature_slam::cli::run_tool("make_bag", [&] {
    const signature_slam::cli::Args args(argc, argv, {});
    if (args.help()) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    args.allow_only(
        {"out", "slambook", "rate", "topic", "odom-frame", "base-frame", "camera-frame"});
    const Frames names{args.get("topic", "/camera/depth_registered/points"),
                       args.get("odom-frame", "odom"), args.get("base-frame", "base_link"),
                       args.get("camera-frame", "camera_rgb_optical_frame")};
    if (!args.has("slambook")) throw std::invalid_argument("give --slambook DIR (see --help)");
    return write_slambook(args, names);
  });
}
