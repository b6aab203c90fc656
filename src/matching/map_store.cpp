// The live landmark map: landmarks held in memory by id, an in-memory SQLite R*Tree of their
// (padded) extent boxes serving the spatial query, rows written through lazily (map_store.hpp).
#include "signature_slam/matching/map_store.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "matching/map_sqlite.hpp"

namespace signature_slam {

using namespace map_detail;

MapStore::Impl::Impl(Db database)
    : db(std::move(database)),
      insert(prepare(db.get(),
                     "INSERT INTO landmark VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)")),
      update(prepare(db.get(),
                     "UPDATE landmark SET min_x = ?2, max_x = ?3, min_y = ?4, max_y = ?5,"
                     " min_z = ?6, max_z = ?7, first_seen = ?8, last_seen = ?9,"
                     " observations = ?10, sig = ?11 WHERE id = ?1")),
      select_box(prepare(db.get(),
                         "SELECT id FROM landmark WHERE max_x >= ?1 AND min_x <= ?2"
                         " AND max_y >= ?3 AND min_y <= ?4 AND max_z >= ?5 AND min_z <= ?6")) {}

void MapStore::Impl::write_row(sqlite3_stmt* stmt, const Entry& entry) {
  const Landmark& lm = entry.landmark;
  const std::vector<unsigned char> sig = encode_signature(lm);
  sqlite3* raw = db.get();
  StmtScope scope(stmt);
  check(raw, sqlite3_bind_int64(stmt, 1, static_cast<sqlite3_int64>(lm.id)), "bind");
  for (int axis = 0; axis < 3; ++axis) {
    check(raw, sqlite3_bind_double(stmt, 2 + 2 * axis, entry.box.min[axis]), "bind");
    check(raw, sqlite3_bind_double(stmt, 3 + 2 * axis, entry.box.max[axis]), "bind");
  }
  check(raw, sqlite3_bind_int64(stmt, 8, lm.first_seen), "bind");
  check(raw, sqlite3_bind_int64(stmt, 9, lm.last_seen), "bind");
  check(raw, sqlite3_bind_int64(stmt, 10, lm.observations), "bind");
  check(raw,
        sqlite3_bind_blob(stmt, 11, sig.data(), static_cast<int>(sig.size()), SQLITE_TRANSIENT),
        "bind");
  check(raw, sqlite3_step(stmt), "write landmark row", SQLITE_DONE);
}

void MapStore::Impl::flush() {
  if (dirty.empty()) return;
  exec(db.get(), "BEGIN");
  try {
    for (const std::uint64_t id : dirty) write_row(update.get(), entries.at(id));
  } catch (...) {
    exec(db.get(), "ROLLBACK");
    throw;
  }
  exec(db.get(), "COMMIT");
  dirty.clear();
}

namespace {

void check_landmark(const Landmark& lm, int colour_bins) {
  const std::string problem = landmark_problem(lm);
  if (!problem.empty()) throw std::invalid_argument("landmark: " + problem);
  if (colour_bins >= 0 && lm.colour_probs.size() != colour_bins) {
    throw std::invalid_argument("landmark has " + std::to_string(lm.colour_probs.size()) +
                                " colour bins, the map " + std::to_string(colour_bins));
  }
}

Box3 padded(const Box3& box) {
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(MapStore::kBoxPadding);
  return {box.min - pad, box.max + pad};
}

// Whether `outer` contains `inner` and is not more than twice the padding larger on any side.
bool still_fits(const Box3& outer, const Box3& inner) {
  const Eigen::Vector3d lo = inner.min - outer.min;
  const Eigen::Vector3d hi = outer.max - inner.max;
  const double slack = 2.0 * MapStore::kBoxPadding;
  return lo.minCoeff() >= 0.0 && hi.minCoeff() >= 0.0 && lo.maxCoeff() <= slack &&
         hi.maxCoeff() <= slack;
}

}  // namespace

MapStore::MapStore() {
  Db db = open_db(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  create_schema(db.get());
  impl_ = std::make_unique<Impl>(std::move(db));
}

MapStore::MapStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MapStore::MapStore(MapStore&&) noexcept = default;
MapStore& MapStore::operator=(MapStore&&) noexcept = default;
MapStore::~MapStore() = default;

std::uint64_t MapStore::add(const Landmark& landmark) {
  check_landmark(landmark, impl_->colour_bins);
  Entry entry{landmark, padded(extent(landmark))};
  entry.landmark.id = impl_->next_id;
  impl_->write_row(impl_->insert.get(), entry);
  impl_->entries.emplace(entry.landmark.id, std::move(entry));
  impl_->colour_bins = static_cast<int>(landmark.colour_probs.size());
  return impl_->next_id++;
}

void MapStore::update(const Landmark& landmark) {
  check_landmark(landmark, impl_->colour_bins);
  const auto it = impl_->entries.find(landmark.id);
  if (it == impl_->entries.end()) {
    throw std::out_of_range("no landmark with id " + std::to_string(landmark.id));
  }
  Entry& entry = it->second;
  const Box3 exact = extent(landmark);
  entry.landmark = landmark;
  if (still_fits(entry.box, exact)) {
    impl_->dirty.insert(landmark.id);
    return;
  }
  entry.box = padded(exact);
  impl_->write_row(impl_->update.get(), entry);
  impl_->dirty.erase(landmark.id);
}

Landmark MapStore::get(std::uint64_t id) const {
  const auto it = impl_->entries.find(id);
  if (it == impl_->entries.end())
    throw std::out_of_range("no landmark with id " + std::to_string(id));
  return it->second.landmark;
}

std::vector<Landmark> MapStore::query_box(const Eigen::Vector3d& centre, double radius) const {
  if (!centre.allFinite() || !std::isfinite(radius) || radius < 0.0) {
    throw std::invalid_argument("query_box: centre and radius must be finite, radius >= 0");
  }
  sqlite3* db = impl_->db.get();
  sqlite3_stmt* stmt = impl_->select_box.get();
  StmtScope scope(stmt);
  for (int axis = 0; axis < 3; ++axis) {
    check(db, sqlite3_bind_double(stmt, 1 + 2 * axis, centre[axis] - radius), "bind");
    check(db, sqlite3_bind_double(stmt, 2 + 2 * axis, centre[axis] + radius), "bind");
  }
  std::vector<std::uint64_t> ids;
  int rc = SQLITE_ROW;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    ids.push_back(static_cast<std::uint64_t>(sqlite3_column_int64(stmt, 0)));
  }
  check(db, rc, "query landmarks", SQLITE_DONE);
  std::sort(ids.begin(), ids.end());
  std::vector<Landmark> out;
  out.reserve(ids.size());
  for (const std::uint64_t id : ids) out.push_back(impl_->entries.at(id).landmark);
  return out;
}

std::vector<Landmark> MapStore::all() const {
  std::vector<Landmark> out;
  out.reserve(impl_->entries.size());
  for (const auto& [id, entry] : impl_->entries) out.push_back(entry.landmark);
  return out;
}

std::size_t MapStore::size() const {
  return impl_->entries.size();
}
std::uint64_t MapStore::next_id() const {
  return impl_->next_id;
}
int MapStore::colour_bins() const {
  return impl_->colour_bins;
}

Box3 MapStore::bounds() const {
  Box3 box;
  bool first = true;
  for (const auto& [id, entry] : impl_->entries) {
    const Box3 e = extent(entry.landmark);
    box.min = first ? e.min : Eigen::Vector3d(box.min.cwiseMin(e.min));
    box.max = first ? e.max : Eigen::Vector3d(box.max.cwiseMax(e.max));
    first = false;
  }
  return box;
}

}  // namespace signature_slam
