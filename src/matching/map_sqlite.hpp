// Internal to the map store: RAII handles over the SQLite C API and the row codec. Not installed.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "signature_slam/matching/map_store.hpp"

namespace signature_slam::map_detail {

/// An SQLite call failed; the message is SQLite's.
class SqliteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DbCloser {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
using Db = std::unique_ptr<sqlite3, DbCloser>;

struct StmtFinalizer {
  void operator()(sqlite3_stmt* stmt) const { sqlite3_finalize(stmt); }
};
using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalizer>;

/// Opens `name` with `flags`; throws SqliteError.
Db open_db(const std::string& name, int flags);
/// Throws SqliteError("<what>: <SQLite message>") unless rc == ok.
void check(sqlite3* db, int rc, const char* what, int ok = SQLITE_OK);
Stmt prepare(sqlite3* db, const char* sql);
void exec(sqlite3* db, const char* sql);
/// Runs a one-row, one-column integer query.
std::int64_t query_int(sqlite3* db, const char* sql);

/// Resets and clears a statement's bindings when leaving a scope.
class StmtScope {
 public:
  explicit StmtScope(sqlite3_stmt* stmt) : stmt_(stmt) {}
  StmtScope(const StmtScope&) = delete;
  StmtScope& operator=(const StmtScope&) = delete;
  ~StmtScope() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

 private:
  sqlite3_stmt* stmt_;
};

/// The schema of a new, empty map (see map_store.hpp).
void create_schema(sqlite3* db);

/// The blob `sig` of a landmark row.
std::vector<unsigned char> encode_signature(const Landmark& lm);
/// Fills the signature fields of `lm` from a blob; false when its size is not 4 (11 + V).
bool decode_signature(const void* data, int bytes, Landmark& lm);
/// The R*Tree extent: mean +- MapStore::kExtentSigmas marginal standard deviations.
Box3 extent(const Landmark& lm);

/// Reads a landmark from columns (id, first_seen, last_seen, observations, sig) starting at 0;
/// throws SqliteError when a column is malformed.
Landmark read_landmark(sqlite3_stmt* stmt);

/// Copies every page of database `from` into `to` (backup API), calling `progress` (if set) with
/// the fraction done after each step; an exception from `progress` propagates.
void copy_database(sqlite3* from, sqlite3* to, const MapStore::SaveProgress& progress);

}  // namespace signature_slam::map_detail

namespace signature_slam {

/// One landmark of the live map and the box its R*Tree row holds (a padded superset of its
/// extent; see MapStore::kBoxPadding).
namespace map_detail {
struct Entry {
  Landmark landmark;
  Box3 box;
};
}  // namespace map_detail

/// The live map: the landmarks by id (authoritative), and an in-memory SQLite database whose
/// R*Tree rows hold their boxes (always current) and signatures (current except for `dirty` ids,
/// written by `flush`).
struct MapStore::Impl {
  map_detail::Db db;
  map_detail::Stmt insert, update, select_box;
  std::map<std::uint64_t, map_detail::Entry> entries;
  std::set<std::uint64_t> dirty;
  std::uint64_t next_id = 1;
  int colour_bins = -1;

  /// Takes an in-memory database that already holds the schema and prepares the statements.
  explicit Impl(map_detail::Db database);
  /// Binds and runs `stmt` (insert or update) with the row of `entry`.
  void write_row(sqlite3_stmt* stmt, const map_detail::Entry& entry);
  /// Writes every dirty row, in one transaction.
  void flush();
  /// Checks every landmark row of a loaded file (`path` for messages) and fills `entries`;
  /// `next_id` and `colour_bins` must be set. Throws MapFileError.
  void read_rows(const std::string& path);
};

}  // namespace signature_slam
