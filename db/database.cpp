#include "db/database.h"

#include <sqlite3.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <utility>

#include "core/errors.h"
#include "db/schema.h"

namespace shearlab::db {
namespace {

// The first words of a statement, on one line: enough to say where an error arose
// without dumping a page of SQL.
std::string sql_excerpt(std::string_view sql) {
  std::string out;
  for (char c : sql) {
    const bool space = c == ' ' || c == '\n' || c == '\t' || c == '\r';
    if (space && (out.empty() || out.back() == ' ')) continue;
    out += space ? ' ' : c;
    if (out.size() >= 60) return out + "...";
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// SQLite's message, named by the file and, for the errors a user can act on, what to do.
[[noreturn]] void fail(sqlite3* db, const std::filesystem::path& file, std::string_view sql) {
  const int code = db ? (sqlite3_extended_errcode(db) & 0xff) : SQLITE_NOMEM;
  const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
  const std::string where = "database " + file.string() + ": ";
  if (code == SQLITE_NOTADB)
    throw InputError(file.string(), "", "is not an SQLite database (" + msg + ")");
  if (code == SQLITE_READONLY)
    throw RuntimeError(where + "cannot write (" + msg + "): the file or its folder is read-only");
  if (code == SQLITE_FULL) throw RuntimeError(where + "the disk is full (" + msg + ")");
  throw RuntimeError(where + msg + (sql.empty() ? "" : " (in: " + sql_excerpt(sql) + ")"));
}

bool is_busy(sqlite3* db) {
  const int code = sqlite3_extended_errcode(db) & 0xff;
  return code == SQLITE_BUSY || code == SQLITE_LOCKED;
}

}  // namespace

Database::Database(const std::filesystem::path& file, Mode mode) : file_(file), mode_(mode) {
  try {
    open();
  } catch (...) {
    sqlite3_close_v2(db_);  // the destructor does not run for a half-built object
    db_ = nullptr;
    throw;
  }
}

void Database::open() {
  const auto& file = file_;
  const auto mode = mode_;
  const int flags =
      mode == Mode::read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(file.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw RuntimeError("database: cannot open " + file.string() + ": " + msg);
  }
  // Many workers write: wait for the lock instead of failing at once.
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  // One statement, so one snapshot: another process migrating a new file at this moment
  // is seen either not at all or complete (tables and user_version together). The header
  // is read here, so a file that is not SQLite shows now, named.
  int version = 0;
  std::string tables;
  const auto probe = [&] {
    Statement s(*this, R"sql(
      SELECT (SELECT user_version FROM pragma_user_version),
        (SELECT group_concat(name, ', ') FROM (SELECT name FROM sqlite_master
          WHERE type IN ('table', 'view') AND name NOT LIKE 'sqlite\_%' ESCAPE '\'
          ORDER BY name LIMIT 6)))sql");
    s.step();
    version = static_cast<int>(s.column_int(0));
    tables = s.column_text(1);
  };
  try {
    probe();
  } catch (const RuntimeError&) {
    // A reader of a WAL file must create FILE-shm beside it; in a read-only folder it
    // cannot. Without a FILE-wal to merge, the main file is the whole database and can be
    // read as immutable.
    const int code = sqlite3_extended_errcode(db_) & 0xff;
    if (mode != Mode::read_only || (code != SQLITE_CANTOPEN && code != SQLITE_READONLY)) throw;
    open_immutable();
    probe();
  }
  if (version > schema_version()) {
    throw RuntimeError("database: " + file.string() + " has schema version " +
                       std::to_string(version) + ", newer than this build knows (" +
                       std::to_string(schema_version()) + ")");
  }
  // Our migrations set user_version in the transaction that creates the tables: tables at
  // version 0 belong to some other program, and switching its file to WAL and adding ours
  // would change it behind its back.
  if (version == 0 && !tables.empty()) {
    throw InputError(file.string(), "",
                     "is an SQLite database of another program (tables: " + tables +
                         "); give --db a new file or a shearlab database");
  }
  if (mode == Mode::read_only) {
    exec("PRAGMA query_only = ON");
    return;
  }
  set_wal();
  // NORMAL is durable across process crashes in WAL mode (only an OS crash can lose the
  // last transactions), and keeps a claim cheap.
  exec("PRAGMA synchronous = NORMAL");
  exec("PRAGMA foreign_keys = ON");
  migrate(*this);
}

void Database::open_immutable() {
  const std::filesystem::path wal = file_.string() + "-wal";
  std::error_code ec;
  if (std::filesystem::exists(wal, ec) && std::filesystem::file_size(wal, ec) > 0) {
    throw RuntimeError("database " + file_.string() +
                       ": cannot be read here: its folder is read-only and " + wal.string() +
                       " holds changes not yet merged into it (open it once where it can be "
                       "written, or copy the folder)");
  }
  sqlite3_close_v2(db_);
  db_ = nullptr;
  std::string uri = "file:";
  for (const char c : std::filesystem::absolute(file_).string()) {
    if (c == '%' || c == '?' || c == '#') {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", static_cast<unsigned char>(c));
      uri += hex;
    } else {
      uri += c;
    }
  }
  uri += "?immutable=1";
  if (sqlite3_open_v2(uri.c_str(), &db_,
                      SQLITE_OPEN_READONLY | SQLITE_OPEN_URI | SQLITE_OPEN_NOMUTEX,
                      nullptr) != SQLITE_OK) {
    fail(db_, file_, "");
  }
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
}

void Database::set_wal() {
  {
    Statement s(*this, "PRAGMA journal_mode");
    if (s.step() && s.column_text(0) == "wal") return;
  }
  // Switching to WAL needs the file to itself for a moment, and SQLite gives up at once
  // (no busy handler) when another process opens the new file at the same time: retry for
  // as long as the busy timeout would have waited.
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(kBusyTimeoutMs);
  for (;;) {
    if (sqlite3_exec(db_, "PRAGMA journal_mode = WAL", nullptr, nullptr, nullptr) == SQLITE_OK)
      return;
    if (!is_busy(db_) || std::chrono::steady_clock::now() > deadline)
      fail(db_, file_, "PRAGMA journal_mode = WAL");
    std::this_thread::sleep_for(std::chrono::milliseconds(5 + std::rand() % 20));
  }
}

Database::~Database() {
  if (db_) sqlite3_close_v2(db_);
}

Database::Database(Database&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), file_(std::move(other.file_)), mode_(other.mode_) {}

Database& Database::operator=(Database&& other) noexcept {
  if (this != &other) {
    if (db_) sqlite3_close_v2(db_);
    db_ = std::exchange(other.db_, nullptr);
    file_ = std::move(other.file_);
    mode_ = other.mode_;
  }
  return *this;
}

void Database::exec(std::string_view sql) {
  const std::string text(sql);
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK)
    fail(db_, file_, text);
}

int Database::changes() const { return sqlite3_changes(db_); }

int Database::user_version() {
  Statement s(*this, "PRAGMA user_version");
  s.step();
  return static_cast<int>(s.column_int(0));
}

Statement::Statement(Database& db, std::string_view sql) : db_(&db) {
  if (sqlite3_prepare_v2(db.handle(), sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr) !=
      SQLITE_OK) {
    fail(db.handle(), db.file(), sql);
  }
  if (!stmt_) throw RuntimeError("database: empty statement");
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

namespace {

// Pragmas that take an argument only to say what to read.
bool pragma_reads(const char* name) {
  static const char* const reads[] = {"table_info",  "table_xinfo",     "index_list",
                                      "index_info",  "index_xinfo",     "foreign_key_list",
                                      "quick_check", "integrity_check", "table_list"};
  for (const char* r : reads) {
    if (sqlite3_stricmp(name, r) == 0) return true;
  }
  return false;
}

extern "C" int deny_writes(void*, int action, const char* a, const char* b, const char*,
                           const char*) {
  if (action == SQLITE_ATTACH || action == SQLITE_DETACH) return SQLITE_DENY;
  if (action == SQLITE_PRAGMA && b && !pragma_reads(a)) return SQLITE_DENY;
  return SQLITE_OK;
}

std::string first_word(std::string_view sql) {
  std::size_t i = 0;
  for (;;) {  // past blanks, comments and opening parentheses
    while (i < sql.size() && (std::isspace(static_cast<unsigned char>(sql[i])) || sql[i] == '('))
      ++i;
    if (sql.substr(i, 2) == "--") {
      i = sql.find('\n', i);
      if (i == std::string_view::npos) return {};
    } else if (sql.substr(i, 2) == "/*") {
      i = sql.find("*/", i);
      if (i == std::string_view::npos) return {};
      i += 2;
    } else {
      break;
    }
  }
  std::string word;
  while (i < sql.size() && std::isalpha(static_cast<unsigned char>(sql[i])))
    word += static_cast<char>(std::toupper(static_cast<unsigned char>(sql[i++])));
  return word;
}

}  // namespace

Statement Statement::read_only_query(Database& db, std::string_view sql) {
  const std::string word = first_word(sql);
  if (word != "SELECT" && word != "WITH" && word != "VALUES" && word != "EXPLAIN" &&
      word != "PRAGMA") {
    throw InputError("", "",
                     "only a query that reads (SELECT, WITH, VALUES, EXPLAIN, PRAGMA) is "
                     "run, not " +
                         (word.empty() ? std::string("this") : word));
  }
  // The authorizer is consulted while a statement is prepared, so it is set around both
  // prepares: the check below and the statement returned.
  struct Authorizer {
    sqlite3* h;
    explicit Authorizer(sqlite3* handle) : h(handle) {
      sqlite3_set_authorizer(h, deny_writes, nullptr);
    }
    ~Authorizer() { sqlite3_set_authorizer(h, nullptr, nullptr); }
  } authorizer(db.handle());
  sqlite3_stmt* first = nullptr;
  const char* tail = nullptr;
  if (sqlite3_prepare_v2(db.handle(), sql.data(), static_cast<int>(sql.size()), &first, &tail) !=
      SQLITE_OK) {
    const std::string msg = sqlite3_errmsg(db.handle());
    throw InputError("", "", msg);
  }
  const bool reads = first && sqlite3_stmt_readonly(first);
  sqlite3_finalize(first);
  if (!reads) throw InputError("", "", "the statement would write; only reading is allowed");
  sqlite3_stmt* second = nullptr;
  const auto rest = static_cast<int>(sql.size() - static_cast<std::size_t>(tail - sql.data()));
  const int rc = sqlite3_prepare_v2(db.handle(), tail, rest, &second, nullptr);
  sqlite3_finalize(second);
  if (rc != SQLITE_OK || second)
    throw InputError("", "", "give one statement (only the first of several would run)");
  return Statement(db, sql.substr(0, static_cast<std::size_t>(tail - sql.data())));
}

Statement& Statement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK)
    fail(db_->handle(), db_->file(), sqlite3_sql(stmt_));
  return *this;
}
Statement& Statement::bind(int index, double value) {
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK)
    fail(db_->handle(), db_->file(), sqlite3_sql(stmt_));
  return *this;
}
Statement& Statement::bind(int index, std::string_view value) {
  if (sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()),
                        SQLITE_TRANSIENT) != SQLITE_OK) {
    fail(db_->handle(), db_->file(), sqlite3_sql(stmt_));
  }
  return *this;
}
Statement& Statement::bind(int index, const std::optional<std::string>& value) {
  return value ? bind(index, std::string_view(*value)) : bind_null(index);
}
Statement& Statement::bind_null(int index) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK)
    fail(db_->handle(), db_->file(), sqlite3_sql(stmt_));
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db_->handle(), db_->file(), sqlite3_sql(stmt_));
}

int Statement::run() {
  while (step()) {
  }
  return sqlite3_changes(db_->handle());
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

int Statement::column_count() const { return sqlite3_column_count(stmt_); }
std::string Statement::column_name(int i) const { return sqlite3_column_name(stmt_, i); }
bool Statement::is_null(int i) const { return sqlite3_column_type(stmt_, i) == SQLITE_NULL; }
std::int64_t Statement::column_int(int i) const { return sqlite3_column_int64(stmt_, i); }
double Statement::column_double(int i) const { return sqlite3_column_double(stmt_, i); }
int Statement::column_type(int i) const { return sqlite3_column_type(stmt_, i); }
std::string Statement::column_text(int i) const {
  const auto* p = sqlite3_column_text(stmt_, i);
  return p ? std::string(reinterpret_cast<const char*>(p),
                         static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)))
           : std::string();
}
std::optional<std::string> Statement::column_optional_text(int i) const {
  if (is_null(i)) return std::nullopt;
  return column_text(i);
}

Transaction::Transaction(Database& db) : db_(&db) { db.exec("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (open_) {
    sqlite3_exec(db_->handle(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

void Transaction::commit() {
  db_->exec("COMMIT");
  open_ = false;
}

double unix_now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

}  // namespace shearlab::db
