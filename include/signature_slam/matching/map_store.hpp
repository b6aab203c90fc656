// The landmark map: an SQLite database with an R*Tree index on the landmark extents.
//
// Design: the landmarks live in memory (by id), and an in-memory SQLite database with
// the file's schema holds one R*Tree row per landmark; the spatial query of the decision layer is
// an R*Tree query on it. A row's box is the landmark's extent padded by kBoxPadding and is
// rewritten only when the extent leaves it (or it grows too loose), so the many small updates of
// matched landmarks touch only memory; their rows are written when the map is saved (an R*Tree
// row update is a delete and a reinsert in the tree: BENCHMARKS.md, decision). `save` then copies
// the database page by page (SQLite backup API) into a temporary file in the target's directory,
// fsyncs it, renames it over the target and fsyncs the directory: a crash or an exception at any
// point leaves the previous file intact. `load` reads the file read-only, checks it (SQLite
// header and size, integrity, application id, schema version, every row) and only then returns
// a map; nothing is written to the file.
//
// File layout (schema version 1): one row per landmark in one R*Tree table, the extent box as
// the indexed columns and the signature in auxiliary columns (so a row, its index entry and a
// landmark are one thing, updated by one statement):
//   landmark  R*Tree(id, min_x, max_x, min_y, max_y, min_z, max_z,
//                    +first_seen, +last_seen, +observations, +sig)
//     box: contains the extent, mean +- kExtentSigmas marginal standard deviations, padded by
//          up to 3 kBoxPadding (float32, rounded outwards)
//     first_seen, last_seen: ns; observations: count
//     sig = little-endian float32 mean[3], covariance upper triangle [xx xy xz yy yz zz], lambda,
//           weight, colour_probs[V]  (4 (11 + V) bytes)
//   meta(key TEXT PRIMARY KEY, value INT): next_id, colour_bins
//   PRAGMA application_id = kApplicationId, PRAGMA user_version = kSchemaVersion
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "signature_slam/matching/landmark.hpp"

namespace signature_slam {

/// A map file cannot be read: its message names the file and the problem.
class MapFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An axis-aligned box, m.
struct Box3 {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

class MapStore {
 public:
  static constexpr int kSchemaVersion = 1;
  static constexpr std::int32_t kApplicationId = 0x53536C6D;  // "SSlm"
  static constexpr double kExtentSigmas = 2.0;  // marginal std devs, half-size of an extent box
  static constexpr double kBoxPadding = 0.02;   // m, padding of the R*Tree box around the extent

  /// Called during `save` with the fraction copied so far (0..1]; an exception thrown from it
  /// aborts the save (the target file is left as it was) and propagates.
  using SaveProgress = std::function<void(double)>;

  /// An empty map.
  MapStore();
  MapStore(MapStore&&) noexcept;
  MapStore& operator=(MapStore&&) noexcept;
  ~MapStore();

  /// Reads and checks a map file; throws MapFileError naming the file and the problem.
  static MapStore load(const std::string& path);
  /// Writes the map to `path` atomically (see above); throws MapFileError on failure.
  void save(const std::string& path, const SaveProgress& progress = {}) const;

  /// Adds a landmark under the next id (its `id` field is ignored) and returns the id. Throws
  /// std::invalid_argument for a signature that is not valid (non-finite, covariance not PSD,
  /// probabilities not summing to 1, lambda or weight <= 0, last_seen < first_seen) or whose
  /// number of colour bins differs from the map's.
  std::uint64_t add(const Landmark& landmark);
  /// Replaces the landmark with `landmark.id`; same checks, and the id must exist.
  void update(const Landmark& landmark);

  /// The landmark with `id`; throws std::out_of_range if there is none.
  Landmark get(std::uint64_t id) const;
  /// Landmarks whose R*Tree box meets the cube `centre` +- `radius`, by id: every landmark whose
  /// extent meets the cube, and possibly some up to 3 kBoxPadding farther.
  std::vector<Landmark> query_box(const Eigen::Vector3d& centre, double radius) const;
  /// Every landmark, by id.
  std::vector<Landmark> all() const;

  std::size_t size() const;
  /// The id the next `add` will return (ids continue after a save and load).
  std::uint64_t next_id() const;
  /// Colour bins V of the map's landmarks; -1 while the map is empty and has never held one.
  int colour_bins() const;
  /// The union of all extent boxes (unpadded); all zero for an empty map.
  Box3 bounds() const;

 private:
  struct Impl;
  explicit MapStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace signature_slam
