// ekf_replay: runs the EKF-SLAM filter offline over a text file of odometry increments and
// landmark measurements and writes the estimated trajectory in TUM format.
//
// Input lines (blank lines and '#' comments ignored):
//   odom  <stamp_ns> <tx> <ty> <tz> <qx> <qy> <qz> <qw>          increment T_prev_curr
//   match <stamp_ns> <id> <base|camera> <x> <y> <z> <n> <c00> <c01> <c02> <c11> <c12> <c22>
//   new   <stamp_ns> <id> <base|camera> ... (as match)           a landmark entering the map
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "config_file.hpp"
#include "signature_slam/ekf/ekf.hpp"

namespace {

using signature_slam::EkfSlam;
using signature_slam::LandmarkMeasurement;
using signature_slam::StampNs;

constexpr const char* kDescription =
    "Runs the EKF (config section 'ekf') over odometry ('odom') and landmark ('match', 'new')\n"
    "lines and writes the pose after every stamp as 't tx ty tz qx qy qz qw' (t in s).";

struct Options {
  std::string input, output, config, T_base_camera;
};

Eigen::Isometry3d read_pose(std::istream& in, const std::string& what) {
  double v[7];
  for (double& x : v)
    if (!(in >> x)) throw std::invalid_argument(what + ": expected tx ty tz qx qy qz qw");
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (!(std::abs(q.norm() - 1.0) < 1e-3))
    throw std::invalid_argument(what + ": quaternion not unit");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

LandmarkMeasurement read_measurement(std::istream& in, const std::string& what) {
  LandmarkMeasurement m;
  std::string frame;
  if (!(in >> m.landmark_id >> frame))
    throw std::invalid_argument(what + ": expected id and frame");
  if (frame != "base" && frame != "camera")
    throw std::invalid_argument(what + ": frame must be 'base' or 'camera', got '" + frame + "'");
  m.frame = frame == "base" ? signature_slam::MeasurementFrame::kBase
                            : signature_slam::MeasurementFrame::kCamera;
  double c[6];
  if (!(in >> m.position.x() >> m.position.y() >> m.position.z() >> m.n_points >> c[0] >> c[1] >>
        c[2] >> c[3] >> c[4] >> c[5]))
    throw std::invalid_argument(what + ": expected x y z n c00 c01 c02 c11 c12 c22");
  m.covariance << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
  return m;
}

void write_pose(std::ostream& out, StampNs stamp, const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  char line[256];
  std::snprintf(line, sizeof line, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n",
                static_cast<double>(stamp) * 1e-9, T.translation().x(), T.translation().y(),
                T.translation().z(), q.x(), q.y(), q.z(), q.w());
  out << line;
}

// One input line after its record kind and stamp.
void apply_line(EkfSlam& ekf, const std::string& kind, StampNs stamp, std::istream& in,
                const std::string& what) {
  if (kind == "odom") {
    ekf.predict(read_pose(in, what), stamp);
  } else if (kind == "match") {
    ekf.update(stamp, {read_measurement(in, what)});
  } else if (kind == "new") {
    ekf.add_landmarks(stamp, {read_measurement(in, what)});
  } else {
    throw std::invalid_argument(what + ": unknown record '" + kind + "' (odom, match, new)");
  }
}

int run(const Options& o) {
  const auto cfg = signature_slam::load_config<signature_slam::EkfConfig>(
      signature_slam::cli::config_source(o.config));
  Eigen::Isometry3d T_bc = Eigen::Isometry3d::Identity();
  if (!o.T_base_camera.empty()) {
    std::istringstream words(o.T_base_camera);
    T_bc = read_pose(words, "--T-base-camera");
  }
  EkfSlam ekf(cfg, T_bc);
  std::ifstream in(o.input);
  if (!in) throw std::invalid_argument("cannot read --input " + o.input);
  std::ofstream out(o.output);
  if (!out) throw std::invalid_argument("cannot write --output " + o.output);
  std::string line;
  std::size_t number = 0;
  bool any = false;
  StampNs current = 0;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream words(line);
    std::string kind;
    if (!(words >> kind) || kind[0] == '#') continue;
    const std::string what = o.input + ":" + std::to_string(number);
    StampNs stamp = 0;
    if (!(words >> stamp)) throw std::invalid_argument(what + ": expected a stamp in ns");
    if (any && stamp != current) write_pose(out, current, ekf.T_map_base());
    apply_line(ekf, kind, stamp, words, what);
    any = true;
    current = stamp;
  }
  if (any) write_pose(out, current, ekf.T_map_base());
  const signature_slam::EkfCounters& c = ekf.counters();
  std::cout << "predictions " << c.predictions << ", accepted " << c.accepted << ", added "
            << c.added << ", reinserted " << c.reinserted << ", gated " << c.gated << ", invalid "
            << c.invalid << ", unknown " << c.unknown << ", duplicate " << c.duplicate
            << ", state full " << c.state_full << ", evicted " << c.evicted
            << ", landmarks in state " << ekf.landmark_ids().size() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "ekf_replay");
  Options o;
  app.add_option("--input", o.input, "events file (odom, match, new lines)")->required();
  app.add_option("--output", o.output, "TUM trajectory to write")->required();
  app.add_option("--config", o.config, "YAML file with an 'ekf' section");
  app.add_option("--T-base-camera", o.T_base_camera, "camera extrinsics: \"tx ty tz qx qy qz qw\"");
  return signature_slam::cli::run_tool(app, argc, argv, [&] { return run(o); });
}
