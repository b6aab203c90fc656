// The live landmark map: SQLite helpers, the in-memory database and its queries.
#include "signature_slam/map_store.hpp"

#include <cmath>
#include <stdexcept>

#include "map_sqlite.hpp"

namespace signature_slam {
namespace map_detail {

Db open_db(const std::string& name, int flags) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(name.c_str(), &raw, flags, nullptr);
  Db db(raw);
  if (rc != SQLITE_OK) {
    throw SqliteError("cannot open: " +
                      std::string(raw != nullptr ? sqlite3_errmsg(raw) : "out of memory"));
  }
  sqlite3_extended_result_codes(raw, 1);
  return db;
}

void check(sqlite3* db, int rc, const char* what, int ok, int ok2) {
  if (rc != ok && rc != ok2) throw SqliteError(std::string(what) + ": " + sqlite3_errmsg(db));
}

Stmt prepare(sqlite3* db, const char* sql) {
  sqlite3_stmt* raw = nullptr;
  check(db, sqlite3_prepare_v3(db, sql, -1, SQLITE_PREPARE_PERSISTENT, &raw, nullptr), sql);
  return Stmt(raw);
}

void exec(sqlite3* db, const char* sql) {
  check(db, sqlite3_exec(db, sql, nullptr, nullptr, nullptr), sql);
}

std::int64_t query_int(sqlite3* db, const char* sql) {
  Stmt stmt = prepare(db, sql);
  check(db, sqlite3_step(stmt.get()), sql, SQLITE_ROW);
  return sqlite3_column_int64(stmt.get(), 0);
}

void create_schema(sqlite3* db) {
  // 2 KiB pages: the smallest file at both 1,000 and 10,000 landmarks (measured, BENCHMARKS.md).
  const std::string pragmas = "PRAGMA page_size = 2048; PRAGMA application_id = " +
                              std::to_string(MapStore::kApplicationId) +
                              "; PRAGMA user_version = " + std::to_string(MapStore::kSchemaVersion);
  exec(db, pragmas.c_str());
  // One R*Tree row per landmark: the extent box indexed, the signature in auxiliary columns.
  exec(db,
       "CREATE VIRTUAL TABLE landmark USING rtree(id, min_x, max_x, min_y, max_y, min_z, max_z,"
       " +first_seen, +last_seen, +observations, +sig);"
       "CREATE TABLE meta(key TEXT PRIMARY KEY, value INT NOT NULL) WITHOUT ROWID;");
}

}  // namespace map_detail

using namespace map_detail;

MapStore::Impl::Impl(Db database)
    : db(std::move(database)),
      insert(prepare(db.get(),
                     "INSERT INTO landmark VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)")),
      update(prepare(db.get(),
                     "UPDATE landmark SET min_x = ?2, max_x = ?3, min_y = ?4, max_y = ?5,"
                     " min_z = ?6, max_z = ?7, first_seen = ?8, last_seen = ?9,"
                     " observations = ?10, sig = ?11 WHERE id = ?1")),
      select_one(prepare(db.get(),
                         "SELECT id, first_seen, last_seen, observations, sig FROM landmark"
                         " WHERE id = ?1")),
      select_box(prepare(db.get(),
                         "SELECT id, first_seen, last_seen, observations, sig FROM landmark"
                         " WHERE max_x >= ?1 AND min_x <= ?2 AND max_y >= ?3 AND min_y <= ?4"
                         " AND max_z >= ?5 AND min_z <= ?6 ORDER BY id")),
      select_all(prepare(db.get(),
                         "SELECT id, first_seen, last_seen, observations, sig FROM landmark"
                         " ORDER BY id")) {}

namespace {

// Binds the 11 columns of a landmark row (see create_schema) to `stmt`.
void bind_row(sqlite3* db, sqlite3_stmt* stmt, const Landmark& lm) {
  const std::vector<unsigned char> sig = encode_signature(lm);
  const Box3 box = extent(lm);
  check(db, sqlite3_bind_int64(stmt, 1, static_cast<sqlite3_int64>(lm.id)), "bind");
  for (int axis = 0; axis < 3; ++axis) {
    check(db, sqlite3_bind_double(stmt, 2 + 2 * axis, box.min[axis]), "bind");
    check(db, sqlite3_bind_double(stmt, 3 + 2 * axis, box.max[axis]), "bind");
  }
  check(db, sqlite3_bind_int64(stmt, 8, lm.first_seen), "bind");
  check(db, sqlite3_bind_int64(stmt, 9, lm.last_seen), "bind");
  check(db, sqlite3_bind_int64(stmt, 10, lm.observations), "bind");
  check(db, sqlite3_bind_blob(stmt, 11, sig.data(), static_cast<int>(sig.size()), SQLITE_TRANSIENT),
        "bind");
}

void check_landmark(const Landmark& lm, int colour_bins) {
  const std::string problem = landmark_problem(lm);
  if (!problem.empty()) throw std::invalid_argument("landmark: " + problem);
  if (colour_bins >= 0 && lm.colour_probs.size() != colour_bins) {
    throw std::invalid_argument("landmark has " + std::to_string(lm.colour_probs.size()) +
                                " colour bins, the map " + std::to_string(colour_bins));
  }
}

std::vector<Landmark> read_all(sqlite3* db, sqlite3_stmt* stmt) {
  std::vector<Landmark> out;
  int rc = SQLITE_ROW;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) out.push_back(read_landmark(stmt));
  check(db, rc, "query landmarks", SQLITE_DONE);
  return out;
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
  Landmark lm = landmark;
  lm.id = impl_->next_id;
  sqlite3* db = impl_->db.get();
  StmtScope scope(impl_->insert.get());
  bind_row(db, impl_->insert.get(), lm);
  check(db, sqlite3_step(impl_->insert.get()), "insert landmark", SQLITE_DONE);
  impl_->colour_bins = static_cast<int>(lm.colour_probs.size());
  ++impl_->count;
  return impl_->next_id++;
}

void MapStore::update(const Landmark& landmark) {
  check_landmark(landmark, impl_->colour_bins);
  sqlite3* db = impl_->db.get();
  StmtScope scope(impl_->update.get());
  bind_row(db, impl_->update.get(), landmark);
  check(db, sqlite3_step(impl_->update.get()), "update landmark", SQLITE_DONE);
  if (sqlite3_changes(db) != 1) {
    throw std::out_of_range("no landmark with id " + std::to_string(landmark.id));
  }
}

Landmark MapStore::get(std::uint64_t id) const {
  sqlite3_stmt* stmt = impl_->select_one.get();
  StmtScope scope(stmt);
  check(impl_->db.get(), sqlite3_bind_int64(stmt, 1, static_cast<sqlite3_int64>(id)), "bind");
  const int rc = sqlite3_step(stmt);
  if (rc == SQLITE_DONE) throw std::out_of_range("no landmark with id " + std::to_string(id));
  check(impl_->db.get(), rc, "get landmark", SQLITE_ROW);
  return read_landmark(stmt);
}

std::vector<Landmark> MapStore::query_box(const Eigen::Vector3d& centre, double radius) const {
  if (!centre.allFinite() || !std::isfinite(radius) || radius < 0.0) {
    throw std::invalid_argument("query_box: centre and radius must be finite, radius >= 0");
  }
  sqlite3_stmt* stmt = impl_->select_box.get();
  StmtScope scope(stmt);
  for (int axis = 0; axis < 3; ++axis) {
    check(impl_->db.get(), sqlite3_bind_double(stmt, 1 + 2 * axis, centre[axis] - radius), "bind");
    check(impl_->db.get(), sqlite3_bind_double(stmt, 2 + 2 * axis, centre[axis] + radius), "bind");
  }
  return read_all(impl_->db.get(), stmt);
}

std::vector<Landmark> MapStore::all() const {
  StmtScope scope(impl_->select_all.get());
  return read_all(impl_->db.get(), impl_->select_all.get());
}

std::size_t MapStore::size() const {
  return impl_->count;
}
std::uint64_t MapStore::next_id() const {
  return impl_->next_id;
}
int MapStore::colour_bins() const {
  return impl_->colour_bins;
}

Box3 MapStore::bounds() const {
  Box3 box;
  if (impl_->count == 0) return box;
  Stmt stmt = prepare(impl_->db.get(),
                      "SELECT min(min_x), max(max_x), min(min_y), max(max_y), min(min_z),"
                      " max(max_z) FROM landmark");
  check(impl_->db.get(), sqlite3_step(stmt.get()), "bounds", SQLITE_ROW);
  for (int axis = 0; axis < 3; ++axis) {
    box.min[axis] = sqlite3_column_double(stmt.get(), 2 * axis);
    box.max[axis] = sqlite3_column_double(stmt.get(), 2 * axis + 1);
  }
  return box;
}

}  // namespace signature_slam
