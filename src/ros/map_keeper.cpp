#include "ros/map_keeper.hpp"

#include <filesystem>
#include <utility>

#include "signature_slam/matching/map_file.hpp"

namespace signature_slam::ros_glue {

MapKeeper::MapKeeper(std::string path, double autosave_period_s, bool save_after_reset,
                     Clock::time_point now)
    : path_(std::move(path)),
      period_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(autosave_period_s))),
      save_after_reset_(save_after_reset),
      last_save_(now.time_since_epoch().count()) {}

MapStore MapKeeper::load(std::string& log) const {
  log.clear();
  if (path_.empty()) return MapStore();
  for (const std::string& file : remove_stale_map_temporaries(path_))
    log += "removed " + file + ", left by an interrupted save; ";
  if (!std::filesystem::exists(path_)) {
    log += "no map at " + path_ + " yet: a new map will be saved there";
    return MapStore();
  }
  MapStore map = MapStore::load(path_);
  log += "loaded " + std::to_string(map.size()) + " landmarks from " + path_;
  return map;
}

void MapKeeper::on_reset() {
  reset_ = true;
  refusal_told_ = false;
  owns_file_ = path_.empty() || !std::filesystem::exists(path_);
}

std::string MapKeeper::save(const MapStore& map, Clock::time_point now) {
  map.save(path_);
  last_save_ = now.time_since_epoch().count();
  return std::to_string(map.size()) + " landmarks saved to " + path_;
}

std::string MapKeeper::save_requested(const MapStore& map) {
  if (path_.empty()) throw MapFileError("parameter ~ros/map_path is not set");
  if (read_only_) {
    throw MapFileError("localisation mode: " + path_ +
                       " is never written (call ~set_mode_mapping first)");
  }
  std::string done = save(map, Clock::now());
  owns_file_ = true;
  return done;
}

std::optional<std::string> MapKeeper::autosave(const MapStore& map, Clock::time_point now) {
  if (path_.empty() || read_only_ || period_ == Clock::duration::zero() ||
      now - last_save() < period_)
    return std::nullopt;
  if (!may_replace()) {
    last_save_ = now.time_since_epoch().count();
    if (std::exchange(refusal_told_, true)) return std::nullopt;
    return "autosave skipped: ~reset cleared the map, and " + path_ +
           " holds the earlier session's (set ~ros/save_after_reset, or call ~save_map)";
  }
  std::string done = "autosave: " + save(map, now);
  owns_file_ = true;
  return done;
}

std::string MapKeeper::save_at_exit(const MapStore* map) {
  if (path_.empty()) return "the map was not saved (~ros/map_path is not set)";
  if (map == nullptr) return "no frame processed: " + path_ + " left as it was";
  if (read_only_) return "localisation mode: " + path_ + " left as it was";
  if (!may_replace()) {
    return path_ + " kept as it was (the earlier session's map): ~reset cleared the map in " +
           "this run; set ~ros/save_after_reset to save over it, or call ~save_map";
  }
  try {
    return save(*map, Clock::now());
  } catch (const std::exception& e) {
    return std::string("error: the map was not saved: ") + e.what();
  }
}

std::string MapKeeper::enter_read_only(const MapStore* map) {
  if (read_only_) return "localisation mode already";
  std::string done = save_at_exit(map);
  read_only_ = true;
  return done;
}

MapKeeper::Clock::time_point MapKeeper::last_save() const {
  return Clock::time_point(Clock::duration(last_save_.load()));
}

double MapKeeper::since_last_save(Clock::time_point now) const {
  return std::chrono::duration<double>(now - last_save()).count();
}

}  // namespace signature_slam::ros_glue
