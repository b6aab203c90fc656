// The options of simulate_bag and simulate_sequence that make a later session of the same room:
// --start-phase F (fraction of the loop; the odometry then starts at the identity, as on a robot
// switched on anew) and --start-time S (s, stamp of the first frame).
#pragma once

#include "cli.hpp"
#include "signature_slam/sim/simulator.hpp"

namespace signature_slam::cli {

struct SessionOptions {
  double start_phase = 0.0;  // fraction of the loop in [0, 1)
  double start_time = 0.0;   // s
  CLI::Option* phase_given = nullptr;
  CLI::Option* time_given = nullptr;
};

inline void add_session_options(CLI::App& app, SessionOptions& o) {
  o.phase_given = number(app, "--start-phase", o.start_phase,
                         "a later session: start at this fraction of the loop, odometry at the "
                         "identity (same --seed: the same room)");
  o.time_given = number(app, "--start-time", o.start_time, "stamp of the first frame (s)");
}

/// `config` with the options given applied, checked again (ConfigError naming
/// simulator/start_phase or simulator/start_time for a value out of range).
inline Validated<SimulatorConfig> with_session(SimulatorConfig config, const SessionOptions& o) {
  if (o.phase_given->count() > 0) {
    config.start_phase = o.start_phase;
    config.odometry_start = "identity";
  }
  if (o.time_given->count() > 0) config.start_time = o.start_time;
  return config;
}

}  // namespace signature_slam::cli
