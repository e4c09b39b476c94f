#include "storage/internal/sqlite.h"

#include <sqlite3.h>

#include <utility>

#include "absl/strings/str_cat.h"

namespace motionq::storage::internal {
namespace {

// This abseil build has its own string_view, which StrCat takes; std::string_view needs a hop.
absl::string_view Absl(std::string_view text) { return {text.data(), text.size()}; }

}  // namespace

absl::Status SqliteError(int code, std::string_view context, std::string_view detail) {
  std::string message =
      absl::StrCat(Absl(context), ": ", Absl(detail), " (SQLite code ", code, ")");
  switch (code & 0xff) {
    case SQLITE_NOTADB:
      return absl::FailedPreconditionError(message);
    case SQLITE_CORRUPT:
      return absl::DataLossError(message);
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return absl::UnavailableError(message);
    case SQLITE_CONSTRAINT:
      return absl::InvalidArgumentError(message);
    case SQLITE_READONLY:
    case SQLITE_PERM:
    case SQLITE_AUTH:
      return absl::PermissionDeniedError(message);
    case SQLITE_CANTOPEN:
      return absl::FailedPreconditionError(message);
    case SQLITE_FULL:
    case SQLITE_NOMEM:
    case SQLITE_TOOBIG:
      return absl::ResourceExhaustedError(message);
    default:
      return absl::InternalError(message);
  }
}

// --- Statement ---

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::RecordBind(int code, int index) {
  if (code != SQLITE_OK && bind_status_.ok()) {
    bind_status_ = connection_->Error(
        code, absl::StrCat("binding parameter ", index, " of \"", sqlite3_sql(stmt_), "\""));
  }
}

Statement& Statement::BindInt64(int index, std::int64_t value) {
  RecordBind(sqlite3_bind_int64(stmt_, index, value), index);
  return *this;
}

Statement& Statement::BindDouble(int index, double value) {
  RecordBind(sqlite3_bind_double(stmt_, index, value), index);
  return *this;
}

Statement& Statement::BindText(int index, std::string_view value) {
  RecordBind(
      sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8),
      index);
  return *this;
}

Statement& Statement::BindBlob(int index, std::string_view bytes) {
  // A zero-length blob must still be a blob, not NULL: SQLite takes a null pointer as NULL.
  static constexpr char kEmpty = 0;
  RecordBind(sqlite3_bind_blob64(stmt_, index, bytes.empty() ? &kEmpty : bytes.data(), bytes.size(),
                                 SQLITE_TRANSIENT),
             index);
  return *this;
}

Statement& Statement::BindNull(int index) {
  RecordBind(sqlite3_bind_null(stmt_, index), index);
  return *this;
}

absl::StatusOr<bool> Statement::Step() {
  if (!bind_status_.ok()) return bind_status_;
  int code = sqlite3_step(stmt_);
  if (code == SQLITE_ROW) return true;
  if (code == SQLITE_DONE) return false;
  return connection_->Error(code, absl::StrCat("running \"", sqlite3_sql(stmt_), "\""));
}

absl::Status Statement::Run() {
  absl::StatusOr<bool> row = Step();
  if (!row.ok()) return row.status();
  if (*row) {
    return absl::InternalError(
        absl::StrCat("statement \"", sqlite3_sql(stmt_), "\" returned rows; expected none"));
  }
  return absl::OkStatus();
}

std::int64_t Statement::ColumnInt64(int column) const {
  return sqlite3_column_int64(stmt_, column);
}

double Statement::ColumnDouble(int column) const { return sqlite3_column_double(stmt_, column); }

std::string_view Statement::ColumnText(int column) const {
  const unsigned char* text = sqlite3_column_text(stmt_, column);
  if (text == nullptr) return {};
  return {reinterpret_cast<const char*>(text),
          static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column))};
}

std::string_view Statement::ColumnBlob(int column) const {
  const void* blob = sqlite3_column_blob(stmt_, column);
  if (blob == nullptr) return {};
  return {static_cast<const char*>(blob),
          static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column))};
}

bool Statement::ColumnIsNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
  bind_status_ = absl::OkStatus();
}

// --- Connection ---

absl::StatusOr<std::unique_ptr<Connection>> Connection::Open(const std::string& path, Mode mode,
                                                             int busy_timeout_ms) {
  int flags = SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_EXRESCODE;
  flags |=
      mode == Mode::kReadOnly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  sqlite3* db = nullptr;
  int code = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  if (code != SQLITE_OK) {
    absl::Status status = SqliteError(code, absl::StrCat("opening ", path),
                                      db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(code));
    sqlite3_close_v2(db);
    return status;
  }
  std::unique_ptr<Connection> connection(new Connection(db, path));
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, busy_timeout_ms);
  return connection;
}

Connection::~Connection() {
  statements_.clear();  // statements must be finalized before the close
  sqlite3_close_v2(db_);
}

absl::Status Connection::Error(int code, std::string_view context) const {
  return SqliteError(code, absl::StrCat(path_, ": ", Absl(context)), sqlite3_errmsg(db_));
}

absl::Status Connection::Execute(std::string_view sql) {
  std::string text(sql);
  char* message = nullptr;
  int code = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &message);
  if (code == SQLITE_OK) return absl::OkStatus();
  std::string detail = message != nullptr ? message : sqlite3_errstr(code);
  sqlite3_free(message);
  return SqliteError(sqlite3_extended_errcode(db_),
                     absl::StrCat(path_, ": running \"", Absl(sql), "\""), detail);
}

absl::StatusOr<ScopedStatement> Connection::Prepare(std::string_view sql) {
  std::string key(sql);
  auto it = statements_.find(key);
  if (it == statements_.end()) {
    sqlite3_stmt* stmt = nullptr;
    int code = sqlite3_prepare_v3(db_, key.data(), static_cast<int>(key.size()),
                                  SQLITE_PREPARE_PERSISTENT, &stmt, nullptr);
    if (code != SQLITE_OK) {
      sqlite3_finalize(stmt);
      return Error(code, absl::StrCat("preparing \"", Absl(sql), "\""));
    }
    it = statements_.emplace(std::move(key), std::unique_ptr<Statement>(new Statement(this, stmt)))
             .first;
  }
  return ScopedStatement(it->second.get());
}

absl::StatusOr<std::int64_t> Connection::QueryInt64(std::string_view sql) {
  absl::StatusOr<ScopedStatement> statement = Prepare(sql);
  if (!statement.ok()) return statement.status();
  absl::StatusOr<bool> row = (*statement)->Step();
  if (!row.ok()) return row.status();
  if (!*row)
    return absl::InternalError(absl::StrCat(path_, ": \"", Absl(sql), "\" returned no row"));
  return (*statement)->ColumnInt64(0);
}

absl::StatusOr<std::string> Connection::QueryText(std::string_view sql) {
  absl::StatusOr<ScopedStatement> statement = Prepare(sql);
  if (!statement.ok()) return statement.status();
  absl::StatusOr<bool> row = (*statement)->Step();
  if (!row.ok()) return row.status();
  if (!*row)
    return absl::InternalError(absl::StrCat(path_, ": \"", Absl(sql), "\" returned no row"));
  return std::string((*statement)->ColumnText(0));
}

absl::Status Connection::CopyTo(Connection& destination, int pages_per_step,
                                const std::function<absl::Status()>& between_steps) {
  sqlite3_backup* backup = sqlite3_backup_init(destination.db_, "main", db_, "main");
  if (backup == nullptr) {
    return destination.Error(sqlite3_extended_errcode(destination.db_), "starting a backup");
  }
  absl::Status status;
  while (status.ok()) {
    const int code = sqlite3_backup_step(backup, pages_per_step);
    if (code == SQLITE_DONE) break;
    // BUSY and LOCKED leave the backup intact: the next step retries.
    if (code != SQLITE_OK && (code & 0xff) != SQLITE_BUSY && (code & 0xff) != SQLITE_LOCKED) {
      status = SqliteError(code, absl::StrCat(path_, ": copying to ", destination.path_),
                           sqlite3_errstr(code));
      break;
    }
    status = between_steps();
  }
  const int finished = sqlite3_backup_finish(backup);
  if (status.ok() && finished != SQLITE_OK) {
    status = destination.Error(finished, absl::StrCat("finishing the copy of ", path_));
  }
  return status;
}

std::int64_t Connection::LastInsertRowId() const { return sqlite3_last_insert_rowid(db_); }

int Connection::Changes() const { return sqlite3_changes(db_); }

// --- Transaction ---

absl::StatusOr<Transaction> Transaction::Begin(Connection& connection, Kind kind) {
  absl::Status status =
      connection.Execute(kind == Kind::kWrite ? "BEGIN IMMEDIATE" : "BEGIN DEFERRED");
  if (!status.ok()) return status;
  return Transaction(&connection);
}

Transaction::~Transaction() {
  // Rollback failing leaves SQLite to roll back on the next open; nothing better to do here.
  if (connection_ != nullptr) (void)connection_->Execute("ROLLBACK");
}

absl::Status Transaction::Commit() {
  if (connection_ == nullptr) return absl::FailedPreconditionError("transaction already ended");
  absl::Status status = connection_->Execute("COMMIT");
  if (status.ok()) connection_ = nullptr;
  return status;
}

}  // namespace motionq::storage::internal
