// make_bag: builds a ROS bag from real recorded frames, for the node and process_bag.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "cli.hpp"
#include "json.hpp"
#include "signature_slam/io/pcd_io.hpp"
#include "signature_slam/io/rgbd_sequence.hpp"
#include "signature_slam/ros/bag_writer.hpp"

namespace {

using signature_slam::StampNs;
namespace cli = signature_slam::cli;

constexpr const char* kDescription =
    "Builds a bag from real recorded frames, a PointCloud2 per frame in the camera's optical "
    "frame.\n"
    "  --pcd-dir DIR: every DIR/*.pcd in name order (a still camera): identity odometry\n"
    "                 (odom -> base) on /tf.\n"
    "  --slambook DIR: an RGB-D folder (color/N.png, depth/N.pgm in mm, pose.txt camera-to-world)\n"
    "                 whose poses, relative to the first one, become odometry on /tf (the camera\n"
    "                 held by hand, the base moving with it).\n"
    "Both write base -> camera on /tf_static as a Kinect mounted level on a robot: the base\n"
    "x forward, z up (REP 103), the optical frame z forward, x right, y down, --camera-height\n"
    "above the base. --images writes, for --slambook, depth (32FC1, m), colour (rgb8) and\n"
    "camera_info in place of the cloud (the node's and process_bag's input 'images').";

struct Options {
  std::string out, pcd_dir, prefix, slambook;
  double rate = 0.0;  // Hz; 0: 4 for PCDs, 1 for slambook
  double camera_height = 0.0;
  bool images = false;
  std::string topic = "/camera/depth_registered/points";
  std::string depth_topic = "/camera/depth_registered/image_raw";
  std::string colour_topic = "/camera/rgb/image_rect_color";
  std::string info_topic = "/camera/rgb/camera_info";
  std::string odom = "odom", base = "base_link", camera = "camera_rgb_optical_frame";
};

void add_options(CLI::App& app, Options& o) {
  app.add_option("--out", o.out, "bag to write (written to FILE.bag.tmp, renamed when complete)")
      ->required();
  auto* pcd = app.add_option("--pcd-dir", o.pcd_dir, "a folder of PCD files");
  app.add_option("--prefix", o.prefix, "with --pcd-dir: only the files whose name starts so");
  auto* slambook = app.add_option("--slambook", o.slambook, "an RGB-D folder (slambook layout)");
  pcd->excludes(slambook);
  cli::number(app, "--rate", o.rate, "Hz, frame rate of the stamps (0: 4 for PCDs, 1 for slambook)")
      ->check(CLI::NonNegativeNumber);
  cli::number(app, "--camera-height", o.camera_height, "m, optical centre above the base");
  app.add_flag("--images", o.images, "with --slambook: depth + colour + camera_info, no cloud");
  app.add_option("--topic", o.topic, "cloud topic")->capture_default_str();
  app.add_option("--depth-topic", o.depth_topic, "depth image topic")->capture_default_str();
  app.add_option("--colour-topic", o.colour_topic, "colour image topic")->capture_default_str();
  app.add_option("--info-topic", o.info_topic, "camera_info topic")->capture_default_str();
  app.add_option("--odom-frame", o.odom, "odometry frame")->capture_default_str();
  app.add_option("--base-frame", o.base, "robot base frame")->capture_default_str();
  app.add_option("--camera-frame", o.camera, "optical frame of the clouds")->capture_default_str();
}

StampNs stamp_of(std::size_t i, double rate) {
  // Bags start at t = 1 s: tf treats a zero stamp as "latest".
  return static_cast<StampNs>((1.0 + static_cast<double>(i) / rate) * 1e9);
}

// The optical frame (z forward, x right, y down) of a level camera on a z-up, x-forward base.
Eigen::Isometry3d T_base_optical(double height) {
  Eigen::Matrix3d axes;
  axes.col(0) = -Eigen::Vector3d::UnitY();
  axes.col(1) = -Eigen::Vector3d::UnitZ();
  axes.col(2) = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = axes;
  T.translation() = Eigen::Vector3d(0.0, 0.0, height);
  return T;
}

void write_frame(signature_slam::ros_glue::BagWriter& bag, const Options& o,
                 signature_slam::RawCloud& cloud, const Eigen::Isometry3d& T_odom_base,
                 const signature_slam::PinholeIntrinsics* images) {
  cloud.frame_id = o.camera;
  bag.write_transform(o.base, o.camera, T_base_optical(o.camera_height), cloud.stamp_ns, true);
  bag.write_transform(o.odom, o.base, T_odom_base, cloud.stamp_ns, false);
  if (images != nullptr) {
    bag.write_images({o.depth_topic, o.colour_topic, o.info_topic}, cloud, *images);
  } else {
    bag.write_cloud(o.topic, cloud);
  }
}

std::size_t write_pcds(const Options& o) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(o.pcd_dir))
    if (entry.path().extension() == ".pcd" &&
        entry.path().filename().string().rfind(o.prefix, 0) == 0)
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::invalid_argument(o.pcd_dir + " holds no .pcd file");
  signature_slam::ros_glue::BagWriter bag(o.out);
  for (std::size_t i = 0; i < files.size(); ++i) {
    signature_slam::RawCloud cloud = signature_slam::load_pcd(files[i].string());
    cloud.stamp_ns = stamp_of(i, o.rate > 0.0 ? o.rate : 4.0);
    write_frame(bag, o, cloud, Eigen::Isometry3d::Identity(), nullptr);
  }
  bag.close();
  return files.size();
}

std::size_t write_slambook(const Options& o) {
  const signature_slam::PinholeIntrinsics intrinsics{518.0, 519.0, 325.5, 253.5};
  const signature_slam::RgbdSequence sequence(o.slambook, intrinsics);
  signature_slam::ros_glue::BagWriter bag(o.out);
  const Eigen::Isometry3d T_base_camera = T_base_optical(o.camera_height);
  const Eigen::Isometry3d T_world_base0 =
      sequence.frame(0).T_world_camera * T_base_camera.inverse();
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    signature_slam::RgbdFrame frame = sequence.frame(i);
    frame.cloud.stamp_ns = stamp_of(i, o.rate > 0.0 ? o.rate : 1.0);
    const Eigen::Isometry3d T_odom_base =
        T_world_base0.inverse() * frame.T_world_camera * T_base_camera.inverse();
    write_frame(bag, o, frame.cloud, T_odom_base, o.images ? &intrinsics : nullptr);
  }
  bag.close();
  return sequence.size();
}

int run(const Options& o) {
  if (o.pcd_dir.empty() == o.slambook.empty()) {
    throw std::invalid_argument("give one of --pcd-dir DIR or --slambook DIR (see --help)");
  }
  if (o.images && o.slambook.empty()) {
    throw std::invalid_argument("--images needs --slambook (PCD files carry no intrinsics)");
  }
  const std::size_t frames = o.pcd_dir.empty() ? write_slambook(o) : write_pcds(o);
  cli::print_line({{"bag", o.out}, {"frames", frames}});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "make_bag");
  Options options;
  add_options(app, options);
  return cli::run_tool(app, argc, argv, [&] { return run(options); });
}
