// Thin RAII helpers over the SQLite C API and the map schema (map_sqlite.hpp).
#include "matching/map_sqlite.hpp"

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

void check(sqlite3* db, int rc, const char* what, int ok) {
  if (rc != ok) throw SqliteError(std::string(what) + ": " + sqlite3_errmsg(db));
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

}  // namespace signature_slam
