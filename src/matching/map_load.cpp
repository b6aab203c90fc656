// Loading a map file: every check of map_store.hpp, then a copy into a fresh in-memory map.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "matching/map_sqlite.hpp"

namespace signature_slam {

using namespace map_detail;

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw MapFileError("map file '" + path + "': " + problem);
}

std::uint32_t big_endian(const unsigned char* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

// Checks the 100-byte SQLite header against the file's size; returns the page size.
int check_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path, "cannot be opened for reading");
  const auto size = static_cast<std::uint64_t>(in.tellg());
  if (size == 0) fail(path, "empty file");
  unsigned char header[100] = {};
  in.seekg(0);
  in.read(reinterpret_cast<char*>(header), sizeof header);
  if (size < sizeof header || std::memcmp(header, "SQLite format 3", 16) != 0) {
    fail(path, "not an SQLite database");
  }
  const std::uint32_t raw_page = big_endian(header + 16, 2);
  const std::uint64_t page = raw_page == 1 ? 65536u : raw_page;
  const std::uint64_t declared = page * big_endian(header + 28, 4);
  if (page < 512 || size % page != 0 || size < declared) {
    fail(path, "truncated: the header declares " + std::to_string(declared) +
                   " bytes, the file has " + std::to_string(size));
  }
  return static_cast<int>(page);
}

std::string single_text(sqlite3* db, const char* sql) {
  Stmt stmt = prepare(db, sql);
  check(db, sqlite3_step(stmt.get()), sql, SQLITE_ROW);
  const unsigned char* text = sqlite3_column_text(stmt.get(), 0);
  return text == nullptr ? "" : reinterpret_cast<const char*>(text);
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

// The tables of the schema (map_store.hpp) and their columns, before anything reads them.
void check_schema(const std::string& path, sqlite3* db) {
  const std::pair<const char*, std::vector<std::string>> tables[] = {
      {"landmark",
       {"id", "min_x", "max_x", "min_y", "max_y", "min_z", "max_z", "first_seen", "last_seen",
        "observations", "sig"}},
      {"meta", {"key", "value"}}};
  for (const auto& [name, expected] : tables) {
    Stmt sql =
        prepare(db, "SELECT lower(sql) FROM sqlite_master WHERE type = 'table' AND name = ?1");
    check(db, sqlite3_bind_text(sql.get(), 1, name, -1, SQLITE_STATIC), "bind");
    if (sqlite3_step(sql.get()) != SQLITE_ROW)
      fail(path, std::string("wrong schema: no table '") + name + "'");
    const unsigned char* text = sqlite3_column_text(sql.get(), 0);
    const bool rtree =
        text != nullptr &&
        std::string(reinterpret_cast<const char*>(text)).find("using rtree(") != std::string::npos;
    if (std::string(name) == "landmark" && !rtree) {
      fail(path, "wrong schema: 'landmark' is not an R*Tree table");
    }
    Stmt info = prepare(db, "SELECT name FROM pragma_table_info(?1)");
    check(db, sqlite3_bind_text(info.get(), 1, name, -1, SQLITE_STATIC), "bind");
    std::vector<std::string> columns;
    while (sqlite3_step(info.get()) == SQLITE_ROW) {
      const unsigned char* column = sqlite3_column_text(info.get(), 0);
      columns.emplace_back(column == nullptr ? "" : reinterpret_cast<const char*>(column));
    }
    if (columns != expected) {
      fail(path, std::string("wrong schema: table '") + name + "' has columns (" + joined(columns) +
                     "), expected (" + joined(expected) + ")");
    }
  }
}

void check_identity(const std::string& path, sqlite3* db) {
  const std::string integrity = single_text(db, "PRAGMA quick_check");
  if (integrity != "ok") fail(path, "corrupt: " + integrity);
  const std::int64_t app = query_int(db, "PRAGMA application_id");
  if (app != MapStore::kApplicationId) {
    fail(path, "not a signature_slam map (application_id " + std::to_string(app) + ")");
  }
  const std::int64_t version = query_int(db, "PRAGMA user_version");
  if (version != MapStore::kSchemaVersion) {
    fail(path, "schema version " + std::to_string(version) + ", this build reads version " +
                   std::to_string(MapStore::kSchemaVersion));
  }
  check_schema(path, db);
  // quick_check sees the B-trees only; the R*Tree's own structure is checked by its module.
  const std::string tree = single_text(db, "SELECT rtreecheck('landmark')");
  if (tree != "ok") fail(path, "corrupt R*Tree: " + tree);
}

std::int64_t meta_value(const std::string& path, sqlite3* db, const char* key) {
  Stmt stmt = prepare(db, "SELECT value FROM meta WHERE key = ?1");
  check(db, sqlite3_bind_text(stmt.get(), 1, key, -1, SQLITE_STATIC), "bind");
  if (sqlite3_step(stmt.get()) != SQLITE_ROW) fail(path, std::string("meta '") + key + "' missing");
  return sqlite3_column_int64(stmt.get(), 0);
}

Box3 row_box(sqlite3_stmt* stmt) {
  Box3 box;
  for (int axis = 0; axis < 3; ++axis) {
    box.min[axis] = sqlite3_column_double(stmt, 5 + 2 * axis);
    box.max[axis] = sqlite3_column_double(stmt, 6 + 2 * axis);
  }
  return box;
}

bool contains(const Box3& box, const Eigen::Vector3f& point) {
  const Eigen::Vector3d p = point.cast<double>();
  return (p - box.min).minCoeff() >= 0.0 && (box.max - p).minCoeff() >= 0.0;
}

}  // namespace

void MapStore::Impl::read_rows(const std::string& path) {
  sqlite3* raw = db.get();
  Stmt stmt = prepare(raw,
                      "SELECT id, first_seen, last_seen, observations, sig, min_x, max_x, min_y,"
                      " max_y, min_z, max_z FROM landmark ORDER BY id");
  int rc = SQLITE_ROW;
  while ((rc = sqlite3_step(stmt.get())) == SQLITE_ROW) {
    const Landmark lm = read_landmark(stmt.get());
    const std::string where = "landmark " + std::to_string(lm.id) + ": ";
    const std::string problem = landmark_problem(lm);
    if (!problem.empty()) fail(path, where + problem);
    if (lm.id == 0 || lm.id >= next_id) fail(path, where + "id outside [1, next_id)");
    if (lm.colour_probs.size() != colour_bins) {
      fail(path, where + "wrong number of colour bins");
    }
    const Box3 box = row_box(stmt.get());
    if (!contains(box, lm.mean)) fail(path, where + "R*Tree box does not contain the mean");
    entries.emplace(lm.id, Entry{lm, box});
  }
  check(raw, rc, "read landmarks", SQLITE_DONE);
}

MapStore MapStore::load(const std::string& path) {
  const int page_size = check_header(path);
  try {
    Db file = open_db(path, SQLITE_OPEN_READONLY);
    check_identity(path, file.get());
    Db memory = open_db(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    exec(memory.get(), ("PRAGMA page_size = " + std::to_string(page_size)).c_str());
    copy_database(file.get(), memory.get(), {});
    file.reset();
    auto impl = std::make_unique<Impl>(std::move(memory));
    sqlite3* db = impl->db.get();
    const std::int64_t next_id = meta_value(path, db, "next_id");
    const std::int64_t colour_bins = meta_value(path, db, "colour_bins");
    if (next_id < 1 || colour_bins < -1 || colour_bins > 65535) {
      fail(path, "meta values out of range");
    }
    impl->next_id = static_cast<std::uint64_t>(next_id);
    impl->colour_bins = static_cast<int>(colour_bins);
    impl->read_rows(path);
    return MapStore(std::move(impl));
  } catch (const SqliteError& e) {
    fail(path, e.what());
  }
}

}  // namespace signature_slam
