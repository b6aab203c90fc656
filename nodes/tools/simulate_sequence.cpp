// simulate_sequence: writes a simulated Kinect sequence to a folder: one binary PCD per
// frame (x y z rgb label, camera frame), groundtruth.txt (T_map_base) and odometry.txt
// (T_odom_base) in TUM format, and objects.txt (the scene's objects, for association scoring).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli.hpp"
#include "config_file.hpp"
#include "signature_slam/io/pcd_io.hpp"
#include "signature_slam/io/trajectory_io.hpp"
#include "signature_slam/sim/simulator.hpp"

namespace {

constexpr const char* kDescription =
    "Writes a simulated Kinect sequence: frame_NNNNNN.pcd, groundtruth.txt, odometry.txt and\n"
    "objects.txt into DIR.";

struct Options {
  std::string out, config;
  unsigned long long seed = 1;
  long long frames = -1;
};

void write_objects(const std::string& path, const signature_slam::Scene& scene) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open " + path + " for writing");
  out << "# id kind centre_x centre_y centre_z half_x half_y half_z r g b (m, map frame)\n";
  const char* names[] = {"box", "cylinder", "sphere"};
  for (const auto& o : scene.objects()) {
    out << o.id << ' ' << names[static_cast<int>(o.kind)] << ' ' << o.centre.x() << ' '
        << o.centre.y() << ' ' << o.centre.z() << ' ' << o.half_extents.x() << ' '
        << o.half_extents.y() << ' ' << o.half_extents.z() << ' ' << int{o.colour[0]} << ' '
        << int{o.colour[1]} << ' ' << int{o.colour[2]} << '\n';
  }
}

int run(const Options& o) {
  using namespace signature_slam;
  const std::string& out_dir = o.out;
  const Validated<SimulatorConfig> cfg = load_config<SimulatorConfig>(cli::config_source(o.config));
  Rng rng(static_cast<Rng::result_type>(o.seed));
  Simulator sim(cfg, rng);
  const auto limit = o.frames >= 0 ? static_cast<unsigned long long>(o.frames)
                                   : static_cast<unsigned long long>(sim.frame_count());
  std::filesystem::create_directories(out_dir);
  write_objects(out_dir + "/objects.txt", sim.scene());
  Trajectory truth, odom;
  SimulatedFrame frame;
  while (truth.size() < limit && sim.next(frame)) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06zu.pcd", frame.index);
    save_pcd(out_dir + name, frame.cloud);
    truth.push_back({frame.stamp_ns, frame.T_map_base});
    odom.push_back({frame.stamp_ns, frame.T_odom_base});
  }
  write_tum(out_dir + "/groundtruth.txt", truth);
  write_tum(out_dir + "/odometry.txt", odom);
  std::printf("simulate_sequence: wrote %zu frames and %zu objects to %s\n", truth.size(),
              sim.scene().objects().size(), out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "simulate_sequence");
  Options o;
  app.add_option("--out", o.out, "folder to write (created if missing)")->required();
  app.add_option("--config", o.config, "YAML file; its 'simulator' section is used");
  signature_slam::cli::number(app, "--seed", o.seed, "random seed");
  signature_slam::cli::number(app, "--frames", o.frames,
                              "write only the first N frames (-1: laps x frames_per_lap)");
  return signature_slam::cli::run_tool(app, argc, argv, [&] { return run(o); });
}
