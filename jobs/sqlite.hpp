#pragma once
/// A thin RAII layer over SQLite's C API: a connection and prepared statements with typed binding, so the
/// store reads as SQL and never leaks a handle. Errors throw StoreError with SQLite's message.
#include <cstdint>
#include <optional>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace ballast::jobs {

/// How a connection may use its file.
enum class OpenMode {
  ReadWrite,  ///< create if needed and write; read-only all the same when the file cannot be written
  ReadOnly,   ///< never write, even where the file could be written
};

/// One open database connection.
class Database {
 public:
  /// Opens the file; WAL journal, foreign keys on, a busy timeout for other processes. A file that cannot be
  /// written (a read-only file system or file) is opened read-only, as is every file with OpenMode::ReadOnly:
  /// read_only() then says so and why, and any write fails with SQLite's "readonly database".
  explicit Database(const std::string& path, OpenMode mode = OpenMode::ReadWrite);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  /// Runs one or more statements that return no rows.
  void execute(const std::string& sql);
  /// The rowid of the last insert.
  std::int64_t last_insert_id() const;
  /// Rows changed by the last statement.
  int changes() const;
  /// The raw handle, for statements.
  sqlite3* handle() const { return db_; }
  /// Whether the connection cannot write.
  bool read_only() const { return !read_only_reason_.empty(); }
  /// Why the connection cannot write ("" when it can).
  const std::string& read_only_reason() const { return read_only_reason_; }

 private:
  void open(const std::string& path, const std::string& query, int flags);
  sqlite3* db_ = nullptr;
  std::string read_only_reason_;
};

/// A prepared statement: bind by 1-based index, step through rows, read columns by 0-based index.
class Statement {
 public:
  /// Prepares `sql` on `db`.
  Statement(Database& db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  /// Binds a whole number.
  Statement& bind(int index, std::int64_t value);
  /// Binds a number.
  Statement& bind(int index, double value);
  /// Binds text.
  Statement& bind(int index, const std::string& value);
  /// Binds a value or NULL.
  Statement& bind(int index, const std::optional<double>& value);
  /// Binds text or NULL.
  Statement& bind(int index, const std::optional<std::string>& value);
  /// Binds NULL.
  Statement& bind_null(int index);
  /// Advances to the next row; false when done.
  bool step();
  /// Runs a statement that returns no rows.
  void run();
  /// Column readers for the current row.
  std::int64_t integer(int column) const;
  /// A REAL column (NULL reads as nullopt).
  std::optional<double> real(int column) const;
  /// A TEXT column ("" for NULL).
  std::string text(int column) const;
  /// Whether the column is NULL.
  bool is_null(int column) const;

 private:
  Database& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace ballast::jobs
