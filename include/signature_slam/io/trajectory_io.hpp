// Trajectories in the TUM RGB-D benchmark format: one pose per line, `t x y z qx qy qz qw`
// (t in seconds, the pose of the moving frame in the fixed frame, Hamilton quaternion), lines
// starting with '#' and blank lines ignored.
#pragma once

#include <Eigen/Geometry>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "signature_slam/common/types.hpp"

namespace signature_slam {

struct StampedPose {
  StampNs stamp_ns = 0;                                    // ns
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // e.g. T_map_base
};

using Trajectory = std::vector<StampedPose>;

/// A malformed trajectory file; the message is "<file>:<line>: <what>".
class TrajectoryFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses TUM text. Stamps are read exactly (decimal seconds to integer nanoseconds, digits
/// beyond 1 ns refused, |t| at most 9223372035 s, so nanosecond integers are refused as out of
/// range). Quaternions within 1e-2 of unit norm are normalised (files written with few digits
/// are a little off), others refused: a quaternion far from unit norm is not a rotation, and
/// normalising it would hide a wrong column order or a corrupt file. Positions beyond 1e9 m are
/// refused. Throws TrajectoryFormatError naming `origin` and the line for a wrong field count,
/// a non-number, a non-finite value, a bad quaternion or a stamp before the previous one (equal
/// stamps are accepted: the TUM ground-truth files round stamps to 0.1 ms and repeat some).
Trajectory read_tum(std::istream& in, const std::string& origin);
/// Reads a TUM file; a file that cannot be opened is a TrajectoryFormatError naming it.
Trajectory read_tum(const std::string& path);

/// A stamp as exact decimal seconds with nine decimals ("1305031102.160407000").
std::string format_stamp(StampNs ns);

/// Writes TUM text: stamps as exact decimal seconds, coordinates with 17 significant digits
/// (so doubles round-trip), a header comment first.
void write_tum(std::ostream& out, const Trajectory& trajectory);
/// Writes a TUM file; throws std::runtime_error naming the file when it cannot be written.
void write_tum(const std::string& path, const Trajectory& trajectory);

}  // namespace signature_slam
