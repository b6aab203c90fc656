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

constexpr const char* kUsage =
    "usage: simulate_sequence --out DIR [--config YAML] [--seed N] [--frames N]\n"
    "  --out DIR      folder to write (created if missing)\n"
    "  --config YAML  config file; its 'simulator' section is used (default: built-in defaults)\n"
    "  --seed N       random seed (default 1)\n"
    "  --frames N     write only the first N frames (default: laps x frames_per_lap)\n"
    "Writes frame_NNNNNN.pcd, groundtruth.txt, odometry.txt and objects.txt into DIR.\n";

unsigned long long parse_count(const std::string& name, const std::string& text) {
  std::size_t used = 0;
  unsigned long long value = 0;
  try {
    value = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || text[0] == '-')
    throw std::invalid_argument("--" + name + " expects a non-negative integer, got '" + text +
                                "'");
  return value;
}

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

int run(int argc, char** argv) {
  using namespace signature_slam;
  const cli::Args args(argc, argv, {});
  if (args.help()) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  args.allow_only({"out", "config", "seed", "frames"});
  if (!args.positional().empty())
    throw std::invalid_argument("unexpected argument '" + args.positional().front() + "'");
  const std::string out_dir = args.require("out");
  const Validated<SimulatorConfig> cfg = load_config<SimulatorConfig>(cli::config_source(args));
  Rng rng(parse_count("seed", args.get("seed", "1")));
  Simulator sim(cfg, rng);
  const auto limit = args.has("frames") ? parse_count("frames", args.get("frames"))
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
  return signature_slam::cli::run_tool("simulate_sequence", [&] { return run(argc, argv); });
}
