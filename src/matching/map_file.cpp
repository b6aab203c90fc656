// Saving the map file atomically: the backup API copies the in-memory database into a temporary
// file beside the target, which is fsynced and renamed over it (see map_store.hpp). The target
// is the path with its symbolic links followed, and a replaced file's mode is kept
// (map_file.hpp).
#include "signature_slam/matching/map_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "matching/map_sqlite.hpp"

namespace signature_slam {

using namespace map_detail;

namespace {

constexpr int kPagesPerStep = 16;

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw MapFileError("map file '" + path + "': " + problem);
}

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

void fsync_path(const std::string& path, int flags, const std::string& target) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) fail(target, "cannot open " + path + " to sync it");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) fail(target, "fsync of " + path + " failed");
}

// Removes the temporary file (and any journal) unless released.
class TempFile {
 public:
  explicit TempFile(std::string path) : path_(std::move(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (path_.empty()) return;
    std::remove(path_.c_str());
    std::remove((path_ + "-journal").c_str());
  }
  const std::string& path() const { return path_; }
  void release() { path_.clear(); }

 private:
  std::string path_;
};

constexpr const char* kTempInfix = ".tmp.";  // temporaries are <target>.tmp.<pid>.<n>

std::string temp_name(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + kTempInfix + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

// The file a save replaces: `path` with its symbolic links followed (a link stays a link and the
// file it points to is written), also when the final target does not exist yet.
std::string resolve_links(const std::string& path) {
  namespace fs = std::filesystem;
  fs::path current = path;
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(current, ec))) return current.string();
    const fs::path target = fs::read_symlink(current, ec);
    if (ec) return current.string();
    current = target.is_absolute() ? target : current.parent_path() / target;
  }
  fail(path, "too many levels of symbolic links");
}

// The permission bits of an existing target, given to its replacement.
void copy_mode(const std::string& target, const std::string& temp, const std::string& path) {
  struct stat st {};
  if (::stat(target.c_str(), &st) != 0) return;
  if (::chmod(temp.c_str(), st.st_mode & 07777) != 0) fail(path, "cannot set the file's mode");
}

// True for "<pid>.<n>" of a process that is not running.
bool from_dead_process(const std::string& suffix) {
  const auto dot = suffix.find('.');
  if (dot == 0 || dot == std::string::npos) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i)
    if (i != dot && (suffix[i] < '0' || suffix[i] > '9')) return false;
  if (dot > 9) return false;
  const long pid = std::stol(suffix.substr(0, dot));
  return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

void write_meta(sqlite3* db, std::uint64_t next_id, int colour_bins) {
  Stmt stmt = prepare(db, "INSERT OR REPLACE INTO meta(key, value) VALUES(?1, ?2)");
  const std::array<std::pair<const char*, std::int64_t>, 2> rows = {
      {{"next_id", static_cast<std::int64_t>(next_id)}, {"colour_bins", colour_bins}}};
  for (const auto& [key, value] : rows) {
    StmtScope scope(stmt.get());
    check(db, sqlite3_bind_text(stmt.get(), 1, key, -1, SQLITE_STATIC), "bind");
    check(db, sqlite3_bind_int64(stmt.get(), 2, value), "bind");
    check(db, sqlite3_step(stmt.get()), "write meta", SQLITE_DONE);
  }
}

}  // namespace

namespace map_detail {

void copy_database(sqlite3* from, sqlite3* to, const MapStore::SaveProgress& progress) {
  sqlite3_backup* backup = sqlite3_backup_init(to, "main", from, "main");
  if (backup == nullptr) throw SqliteError(sqlite3_errmsg(to));
  int rc = SQLITE_OK;
  try {
    while ((rc = sqlite3_backup_step(backup, kPagesPerStep)) == SQLITE_OK) {
      const int total = sqlite3_backup_pagecount(backup);
      if (progress && total > 0) {
        progress(1.0 - static_cast<double>(sqlite3_backup_remaining(backup)) / total);
      }
    }
  } catch (...) {
    sqlite3_backup_finish(backup);
    throw;
  }
  sqlite3_backup_finish(backup);
  if (rc != SQLITE_DONE) throw SqliteError(sqlite3_errstr(rc));
  if (progress) progress(1.0);
}

}  // namespace map_detail

std::vector<std::string> remove_stale_map_temporaries(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target = resolve_links(path);
  const std::string prefix = target.filename().string() + kTempInfix;
  std::vector<std::string> removed;
  std::error_code ec;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    std::string suffix = name.substr(prefix.size());
    const std::string journal = "-journal";
    if (suffix.size() > journal.size() &&
        suffix.compare(suffix.size() - journal.size(), journal.size(), journal) == 0)
      suffix.resize(suffix.size() - journal.size());
    if (from_dead_process(suffix) && fs::remove(entry.path(), ec))
      removed.push_back(entry.path().string());
  }
  return removed;
}

void MapStore::save(const std::string& path, const SaveProgress& progress) const {
  const std::string target = resolve_links(path);
  TempFile temp(temp_name(target));
  try {
    impl_->flush();
    write_meta(impl_->db.get(), impl_->next_id, impl_->colour_bins);
    Db out = open_db(temp.path(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    // The temporary file is discarded on any failure and synced explicitly below, so it needs
    // neither a journal nor SQLite's own syncs.
    exec(out.get(), "PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF");
    copy_database(impl_->db.get(), out.get(), progress);
    out.reset();
  } catch (const SqliteError& e) {
    fail(path, std::string("save failed, previous file left intact: ") + e.what());
  }
  copy_mode(target, temp.path(), path);
  fsync_path(temp.path(), O_RDONLY, path);
  if (std::rename(temp.path().c_str(), target.c_str()) != 0) {
    fail(path, "cannot rename " + temp.path() + " over " + target);
  }
  temp.release();
  fsync_path(directory_of(target), O_RDONLY | O_DIRECTORY, path);
}

}  // namespace signature_slam
