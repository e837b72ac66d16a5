#pragma once
// RAII wrappers over the SQLite C API: one class per resource (connection, prepared
// statement, transaction). Errors throw RuntimeError with SQLite's message.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace shearlab::db {

// One connection. A read-write connection is put in WAL mode with a busy timeout and
// migrated forward to the current schema (db/schema.h) when opened. A file that is not
// SQLite, or an SQLite file of another program (tables but no user_version), is refused
// with InputError naming it, before anything in it changes. A read-only connection to a
// file in a read-only folder (no FILE-shm can be made) reads it as immutable when no
// FILE-wal holds unmerged changes.
class Database {
 public:
  enum class Mode { read_write, read_only };

  explicit Database(const std::filesystem::path& file, Mode mode = Mode::read_write);
  ~Database();
  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // Runs one or more statements without results.
  void exec(std::string_view sql);
  // Rows changed by the last INSERT/UPDATE/DELETE on this connection.
  int changes() const;
  sqlite3* handle() const { return db_; }
  const std::filesystem::path& file() const { return file_; }
  Mode mode() const { return mode_; }
  int user_version();

  // How long a statement waits for another connection's lock before it fails.
  static constexpr int kBusyTimeoutMs = 30000;

 private:
  void open();
  void open_immutable();
  void set_wal();

  sqlite3* db_ = nullptr;
  std::filesystem::path file_;
  Mode mode_ = Mode::read_write;
};

// A prepared statement; bind parameters by 1-based index, step through rows.
class Statement {
 public:
  Statement(Database& db, std::string_view sql);
  ~Statement();
  // One statement of a user's SQL that only reads (SELECT, WITH, VALUES, EXPLAIN, or a
  // PRAGMA that reads): several statements, writes, ATTACH/DETACH, VACUUM (INTO) and
  // pragmas that set something throw InputError.
  static Statement read_only_query(Database& db, std::string_view sql);
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind(int index, const std::string& value) {
    return bind(index, std::string_view(value));
  }
  Statement& bind(int index, const std::optional<std::string>& value);
  Statement& bind_null(int index);

  // Advances to the next row; false when done. Throws on error.
  bool step();
  // Runs a statement that returns no rows; returns the number of rows changed.
  int run();
  void reset();

  int column_count() const;
  std::string column_name(int i) const;
  bool is_null(int i) const;
  std::int64_t column_int(int i) const;
  double column_double(int i) const;
  std::string column_text(int i) const;  // "" for NULL
  std::optional<std::string> column_optional_text(int i) const;
  // The value rendered for display/export: NULL as "", numbers as SQLite prints them.
  int column_type(int i) const;

 private:
  Database* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE (takes the write lock now, so a claim cannot race) ... COMMIT;
// rolls back in the destructor if not committed.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database* db_;
  bool open_ = true;
};

// Seconds since the epoch, as a double (leases, heartbeats and events use it).
double unix_now();

}  // namespace shearlab::db
