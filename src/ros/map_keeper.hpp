// When the node saves its map to ~ros/map_path: on ~save_map, every autosave period (from the
// worker) and at exit. After ~reset the map in memory is a new session's: an automatic save
// (autosave, exit) then replaces the file of the earlier session only when ~ros/save_after_reset
// is set, or when the file is this new session's own (there was none at the reset, or ~save_map
// wrote it since). In localisation mode (read only) the file is never written, by any of them.
// No ROS here, so that the rules are unit-tested.
#pragma once

#include <atomic>
#include <chrono>
#include <optional>
#include <string>

#include "signature_slam/matching/map_store.hpp"

namespace signature_slam::ros_glue {

class MapKeeper {
 public:
  using Clock = std::chrono::steady_clock;

  /// `path` "" saves nothing; `autosave_period_s` 0 = no autosave.
  MapKeeper(std::string path, double autosave_period_s, bool save_after_reset,
            Clock::time_point now = Clock::now());

  /// Removes the temporaries of an interrupted save (see MapStore) and loads the map at the
  /// path if there is one; `log` says what happened. Throws MapFileError for a bad file.
  MapStore load(std::string& log) const;

  void on_reset();
  /// Localisation mode: while set, no save of any kind writes the file.
  void set_read_only(bool read_only) { read_only_ = read_only; }
  /// Into localisation mode during a run: first saves what mapping added (`map`, null before the
  /// first frame) by the rules of the exit save, then no more saves; returns what was done.
  std::string enter_read_only(const MapStore* map);
  /// ~save_map: saves (throws MapFileError on failure) and returns what was done.
  std::string save_requested(const MapStore& map);
  /// An autosave when the period has passed since the last save; returns a message when it
  /// saved or when it was refused (the latter once per reset), nullopt when it had nothing to do.
  /// Throws MapFileError on a failed save.
  std::optional<std::string> autosave(const MapStore& map, Clock::time_point now = Clock::now());
  /// The exit save; returns what was done (a failure is reported, not thrown).
  std::string save_at_exit(const MapStore* map);

  const std::string& path() const { return path_; }
  /// Seconds since the last save (or since the start), for the diagnostics.
  double since_last_save(Clock::time_point now = Clock::now()) const;

 private:
  bool may_replace() const { return !reset_ || save_after_reset_ || owns_file_; }
  Clock::time_point last_save() const;
  std::string save(const MapStore& map, Clock::time_point now);

  std::string path_;
  Clock::duration period_;
  bool save_after_reset_;
  std::atomic<Clock::rep> last_save_;  // Clock ticks; read by the diagnostics thread
  bool reset_ = false;                 // ~reset was called in this run
  bool owns_file_ = false;             // the file at path_ holds the session after the reset
  bool refusal_told_ = false;
  bool read_only_ = false;  // localisation mode
};

}  // namespace signature_slam::ros_glue
