// make_bag: builds a ROS bag from real recorded frames, for the node and process_bag.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "cli.hpp"
#include "signature_slam/io/pcd_io.hpp"
#include "signature_slam/io/rgbd_sequence.hpp"
#include "signature_slam/ros/bag_writer.hpp"

namespace {

constexpr const char* kUsage =
    R"(usage: make_bag (--pcd-dir DIR | --slambook DIR) --out FILE.bag [options]

Builds a bag from real recorded frames, a PointCloud2 per frame in the camera's optical frame.
  --pcd-dir DIR: every DIR/*.pcd in name order (a still camera): identity odometry
                 (odom -> base) on /tf.
  --slambook DIR: an RGB-D folder (color/N.png, depth/N.pgm in mm, pose.txt camera-to-world);
                 the poses, relative to the first one, become odometry on /tf (the camera held by
                 hand: base = camera).
Both write an identity base -> camera transform on /tf_static.

options:
  --out FILE.bag         bag to write (written to FILE.bag.tmp, renamed when complete)
  --pcd-dir DIR          a folder of PCD files
  --prefix TEXT          with --pcd-dir: only the files whose name starts with TEXT
  --slambook DIR         an RGB-D folder
  --rate HZ              frame rate of the stamps (default 4 for PCDs, 1 for slambook)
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

double rate_of(const signature_slam::cli::Args& args, const char* fallback) {
  const double rate = std::stod(args.get("rate", fallback));
  if (!(rate > 0.0)) throw std::invalid_argument("--rate must be > 0");
  return rate;
}

void write_frame(signature_slam::ros_glue::BagWriter& bag, const Frames& names,
                 signature_slam::RawCloud& cloud, const Eigen::Isometry3d& T_odom_base) {
  cloud.frame_id = names.camera;
  bag.write_transform(names.base, names.camera, Eigen::Isometry3d::Identity(), cloud.stamp_ns,
                      true);
  bag.write_transform(names.odom, names.base, T_odom_base, cloud.stamp_ns, false);
  bag.write_cloud(names.topic, cloud);
}

int write_pcds(const signature_slam::cli::Args& args, const Frames& names) {
  const double rate = rate_of(args, "4");
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(args.require("pcd-dir")))
    if (entry.path().extension() == ".pcd" &&
        entry.path().filename().string().rfind(args.get("prefix"), 0) == 0)
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::invalid_argument(args.get("pcd-dir") + " holds no .pcd file");
  signature_slam::ros_glue::BagWriter bag(args.require("out"));
  for (std::size_t i = 0; i < files.size(); ++i) {
    signature_slam::RawCloud cloud = signature_slam::load_pcd(files[i].string());
    cloud.stamp_ns = stamp_of(i, rate);
    write_frame(bag, names, cloud, Eigen::Isometry3d::Identity());
  }
  bag.close();
  std::printf("{\"bag\": \"%s\", \"frames\": %zu}\n", args.get("out").c_str(), files.size());
  return 0;
}

int write_slambook(const signature_slam::cli::Args& args, const Frames& names) {
  const double rate = rate_of(args, "1");
  const signature_slam::RgbdSequence sequence(args.require("slambook"));
  signature_slam::ros_glue::BagWriter bag(args.require("out"));
  const Eigen::Isometry3d T_world_odom = sequence.frame(0).T_world_camera;
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    signature_slam::RgbdFrame frame = sequence.frame(i);
    frame.cloud.stamp_ns = stamp_of(i, rate);
    write_frame(bag, names, frame.cloud, T_world_odom.inverse() * frame.T_world_camera);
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
    args.allow_only({"out", "pcd-dir", "prefix", "slambook", "rate", "topic", "odom-frame",
                     "base-frame", "camera-frame"});
    const Frames names{args.get("topic", "/camera/depth_registered/points"),
                       args.get("odom-frame", "odom"), args.get("base-frame", "base_link"),
                       args.get("camera-frame", "camera_rgb_optical_frame")};
    if (args.has("pcd-dir") == args.has("slambook")) {
      throw std::invalid_argument("give one of --pcd-dir DIR or --slambook DIR (see --help)");
    }
    return args.has("pcd-dir") ? write_pcds(args, names) : write_slambook(args, names);
  });
}
