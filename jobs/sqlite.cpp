#include "jobs/sqlite.hpp"

#include <sqlite3.h>

#include <filesystem>

#include "jobs/errors.hpp"

namespace ballast::jobs {

namespace {
[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  throw StoreError(what + ": " + (db ? sqlite3_errmsg(db) : "out of memory"));
}

// A file name as an SQLite URI path: '%', '?' and '#' would otherwise start an escape, the query or the end.
std::string uri_path(const std::string& path) {
  std::string out = "file:";
  for (const char c : path) {
    if (c == '%') out += "%25";
    else if (c == '?') out += "%3f";
    else if (c == '#') out += "%23";
    else out += c;
  }
  return out;
}

}  // namespace

void Database::open(const std::string& path, const std::string& query, int flags) {
  sqlite3_close(db_);
  db_ = nullptr;
  const std::string uri = uri_path(path) + query;
  if (sqlite3_open_v2(uri.c_str(), &db_, flags | SQLITE_OPEN_URI | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError("cannot open database " + path + ": " + message);
  }
  // Another process (a second server by mistake, the sqlite3 shell) may hold a lock for a moment.
  sqlite3_busy_timeout(db_, 5000);
}

Database::Database(const std::string& path, OpenMode mode) {
  if (mode == OpenMode::ReadOnly) {
    open(path, "?mode=ro", SQLITE_OPEN_READONLY);
    read_only_reason_ = "opened read-only on request";
  } else {
    // SQLite opens a file it cannot write read-only without saying so (a read-only mount, a file without
    // write permission); sqlite3_db_readonly tells.
    open(path, "", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    if (sqlite3_db_readonly(db_, "main") == 1) read_only_reason_ = "its file or file system cannot be written";
  }
  if (read_only()) {
    // A WAL database needs its -shm file to be read, and on a read-only file system that cleanly closed
    // without one it cannot be made: read it as immutable then, which is true there, since nothing can
    // write it (https://www.sqlite.org/wal.html#readonly).
    if (sqlite3_exec(db_, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr) == SQLITE_CANTOPEN) {
      // Immutable reads skip the write-ahead log: commits left in one (a crash) would be silently missing.
      std::error_code ignored;
      if (std::filesystem::file_size(path + "-wal", ignored) > 0 && !ignored) {
        throw StoreError("cannot read database " + path + ": its write-ahead log " + path +
                         "-wal holds commits that cannot be read where the file system is read-only; copy both "
                         "files to a writable folder and serve the copy");
      }
      open(path, "?immutable=1", SQLITE_OPEN_READONLY);
    }
    execute("PRAGMA foreign_keys=ON;");
    return;
  }
  // WAL lets readers proceed while a worker commits; synchronous=NORMAL is durable in WAL up to power loss
  // of the last transaction, never corrupting.
  execute("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON;");
}

Database::~Database() { sqlite3_close(db_); }

void Database::execute(const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string reason = message ? message : "unknown error";
    sqlite3_free(message);
    throw StoreError("SQL failed (" + sql.substr(0, 60) + "...): " + reason);
  }
}

std::int64_t Database::last_insert_id() const { return sqlite3_last_insert_rowid(db_); }

int Database::changes() const { return sqlite3_changes(db_); }

Statement::Statement(Database& db, const std::string& sql) : db_(db) {
  if (sqlite3_prepare_v2(db.handle(), sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
    fail(db.handle(), "cannot prepare '" + sql.substr(0, 60) + "'");
  }
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK) fail(db_.handle(), "bind");
  return *this;
}

Statement& Statement::bind(int index, double value) {
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK) fail(db_.handle(), "bind");
  return *this;
}

Statement& Statement::bind(int index, const std::string& value) {
  if (sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    fail(db_.handle(), "bind");
  return *this;
}

Statement& Statement::bind(int index, const std::optional<double>& value) {
  return value ? bind(index, *value) : bind_null(index);
}

Statement& Statement::bind(int index, const std::optional<std::string>& value) {
  return value ? bind(index, *value) : bind_null(index);
}

Statement& Statement::bind_null(int index) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK) fail(db_.handle(), "bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db_.handle(), "step");
}

void Statement::run() {
  while (step()) {
  }
}

std::int64_t Statement::integer(int column) const { return sqlite3_column_int64(stmt_, column); }

std::optional<double> Statement::real(int column) const {
  if (is_null(column)) return std::nullopt;
  return sqlite3_column_double(stmt_, column);
}

std::string Statement::text(int column) const {
  const auto* data = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  return data ? std::string(data, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column))) : std::string();
}

bool Statement::is_null(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }

}  // namespace ballast::jobs
