// A thin RAII wrapper over the SQLite C API: connections, cached prepared statements and
// transactions, all reporting absl::Status.
//
// A Connection and its statements belong to one thread at a time (SQLite connections are
// opened with SQLITE_OPEN_NOMUTEX); the caller serializes access. Statements are owned by
// their Connection and live as long as it does.
#ifndef MOTIONQ_STORAGE_INTERNAL_SQLITE_H_
#define MOTIONQ_STORAGE_INTERNAL_SQLITE_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

struct sqlite3;
struct sqlite3_stmt;

namespace motionq::storage::internal {

// Maps a SQLite result code to a status with `context` and SQLite's message.
absl::Status SqliteError(int code, std::string_view context, std::string_view detail);

class Connection;

// A prepared statement. Bind* calls chain and record the first failure, which the next
// Step/Run reports, so call sites stay short without losing any error.
class Statement {
 public:
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in SQLite.
  Statement& BindInt64(int index, std::int64_t value);
  Statement& BindDouble(int index, double value);
  Statement& BindText(int index, std::string_view value);  // copied by SQLite
  Statement& BindBlob(int index, std::string_view bytes);  // copied by SQLite
  Statement& BindNull(int index);

  // Advances to the next row: true when a row is available, false when done.
  absl::StatusOr<bool> Step();
  // Steps to completion, expecting no rows.
  absl::Status Run();

  // Column accessors for the current row (0-based). Views stay valid until the next Step.
  std::int64_t ColumnInt64(int column) const;
  double ColumnDouble(int column) const;
  std::string_view ColumnText(int column) const;
  std::string_view ColumnBlob(int column) const;
  bool ColumnIsNull(int column) const;

  // Resets the statement and clears its bindings; done automatically by ScopedStatement.
  void Reset();

 private:
  friend class Connection;
  Statement(Connection* connection, sqlite3_stmt* stmt) : connection_(connection), stmt_(stmt) {}
  void RecordBind(int code, int index);

  Connection* connection_;
  sqlite3_stmt* stmt_;
  absl::Status bind_status_;
};

// Borrows a cached statement and resets it when the scope ends, so the next user starts clean
// and no read transaction is held open by a half-stepped statement.
class ScopedStatement {
 public:
  explicit ScopedStatement(Statement* statement) : statement_(statement) {}
  ScopedStatement(ScopedStatement&& other) noexcept : statement_(other.statement_) {
    other.statement_ = nullptr;
  }
  ScopedStatement& operator=(ScopedStatement&&) = delete;
  ~ScopedStatement() {
    if (statement_ != nullptr) statement_->Reset();
  }
  Statement* operator->() const { return statement_; }
  Statement& operator*() const { return *statement_; }

 private:
  Statement* statement_;
};

class Connection {
 public:
  enum class Mode { kReadWriteCreate, kReadOnly };

  // Opens `path`. SQLite reads the file lazily, so a bad file surfaces on the first query.
  static absl::StatusOr<std::unique_ptr<Connection>> Open(const std::string& path, Mode mode,
                                                          int busy_timeout_ms);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Runs one or more statements without results (PRAGMAs, DDL, BEGIN/COMMIT).
  absl::Status Execute(std::string_view sql);
  // The cached prepared statement for `sql`, preparing it on first use.
  absl::StatusOr<ScopedStatement> Prepare(std::string_view sql);

  // Single-value queries, e.g. PRAGMAs: the first column of the first row.
  absl::StatusOr<std::int64_t> QueryInt64(std::string_view sql);
  absl::StatusOr<std::string> QueryText(std::string_view sql);

  // Copies this connection's main database into `destination`'s (replacing it) with SQLite's
  // online backup API, `pages_per_step` pages at a time; `between_steps` runs after each step
  // and a non-OK status from it stops the copy and is returned. Open a read transaction on this
  // connection first to copy one snapshot: the copy then reuses it, so commits made by other
  // connections meanwhile neither restart the copy nor appear in it.
  absl::Status CopyTo(Connection& destination, int pages_per_step,
                      const std::function<absl::Status()>& between_steps);

  std::int64_t LastInsertRowId() const;
  int Changes() const;
  const std::string& path() const { return path_; }

  // For Statement's error messages.
  absl::Status Error(int code, std::string_view context) const;

 private:
  Connection(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}

  sqlite3* db_;
  std::string path_;
  std::unordered_map<std::string, std::unique_ptr<Statement>> statements_;
};

// BEGIN on construction (via Begin), ROLLBACK on destruction unless Commit succeeded.
class Transaction {
 public:
  enum class Kind { kRead, kWrite };  // DEFERRED for reads; IMMEDIATE takes the write lock now

  static absl::StatusOr<Transaction> Begin(Connection& connection, Kind kind);
  Transaction(Transaction&& other) noexcept : connection_(other.connection_) {
    other.connection_ = nullptr;
  }
  Transaction& operator=(Transaction&&) = delete;
  ~Transaction();

  absl::Status Commit();

 private:
  explicit Transaction(Connection* connection) : connection_(connection) {}
  Connection* connection_;  // null once committed or rolled back
};

}  // namespace motionq::storage::internal

#endif  // MOTIONQ_STORAGE_INTERNAL_SQLITE_H_
