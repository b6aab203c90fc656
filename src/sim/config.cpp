// SimulatorConfig's waypoint rule and its checks across fields (the rule of each field is beside
// its key in simulator.hpp).
#include <algorithm>
#include <cmath>

#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {

bool SimulatorConfig::is_waypoint_loop(const std::vector<double>& w) {
  if (w.empty()) return true;
  if (w.size() % 2 != 0 || w.size() < 6) return false;
  for (std::size_t i = 0; i + 1 < w.size(); i += 2) {
    const std::size_t j = (i + 2) % w.size();
    if (!(std::hypot(w[j] - w[i], w[j + 1] - w[i + 1]) > 1e-2)) return false;
  }
  return true;
}

void SimulatorConfig::validate_relations(const RelationCheck& check) const {
  check(door_width < room_width, "door_width", door_width,
        "< " + check.ref("room_width", room_width));
  check(door_height <= room_height, "door_height", door_height,
        "<= " + check.ref("room_height", room_height));
  check(object_size_max >= object_size_min, "object_size_max", object_size_max,
        ">= " + check.ref("object_size_min", object_size_min));
  check(object_size_max < room_height, "object_size_max", object_size_max,
        "< " + check.ref("room_height", room_height));
  const double half_side = std::min(room_length, room_width) / 2.0;
  check(object_size_max <= half_side, "object_size_max", object_size_max,
        "<= half the smaller room side (" + config_text(half_side) + ")");
  check(camera_height < room_height, "camera_height", camera_height,
        "< " + check.ref("room_height", room_height));
  check(max_range > min_range, "max_range", max_range, "> " + check.ref("min_range", min_range));
}

}  // namespace signature_slam
