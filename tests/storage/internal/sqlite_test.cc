#include "storage/internal/sqlite.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/storage/store_test_util.h"

namespace motionq::storage::internal {
namespace {

using ::testing::HasSubstr;

std::unique_ptr<Connection> OpenOrDie(const std::string& path) {
  auto connection = Connection::Open(path, Connection::Mode::kReadWriteCreate, 1000);
  EXPECT_TRUE(connection.ok()) << connection.status();
  return connection.ok() ? std::move(*connection) : nullptr;
}

TEST(SqliteTest, PreparedStatementsAreCachedAndReset) {
  testing::TempDir dir;
  auto db = OpenOrDie(dir.File("t.db"));
  ASSERT_NE(db, nullptr);
  ASSERT_TRUE(db->Execute("CREATE TABLE t (k INTEGER PRIMARY KEY, v TEXT, b BLOB)").ok());
  for (int i = 0; i < 3; ++i) {
    auto insert = db->Prepare("INSERT INTO t (k, v, b) VALUES (?, ?, ?)");
    ASSERT_TRUE(insert.ok());
    ASSERT_TRUE(
        (*insert)->BindInt64(1, i).BindText(2, "v" + std::to_string(i)).BindBlob(3, "").Run().ok());
  }
  Statement* first = nullptr;
  {
    auto once = db->Prepare("SELECT 1");
    ASSERT_TRUE(once.ok());
    first = &**once;
  }
  auto again = db->Prepare("SELECT 1");
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(&**again, first) << "the second Prepare of the same SQL must hit the cache";
  auto select = db->Prepare("SELECT v, b IS NULL, length(b) FROM t WHERE k = ?");
  ASSERT_TRUE(select.ok());
  auto row = (*select)->BindInt64(1, 2).Step();
  ASSERT_TRUE(row.ok() && *row);
  EXPECT_EQ((*select)->ColumnText(0), "v2");
  EXPECT_EQ((*select)->ColumnInt64(1), 0) << "an empty blob must not turn into NULL";
  EXPECT_EQ((*select)->ColumnInt64(2), 0);
  EXPECT_EQ(*db->QueryInt64("SELECT count(*) FROM t"), 3);
}

TEST(SqliteTest, ErrorsCarryContextAndCodes) {
  testing::TempDir dir;
  auto db = OpenOrDie(dir.File("t.db"));
  ASSERT_NE(db, nullptr);
  auto bad = db->Prepare("SELEKT 1");
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInternal);
  EXPECT_THAT(bad.status().message(), HasSubstr("SELEKT"));
  ASSERT_TRUE(db->Execute("CREATE TABLE u (k INTEGER PRIMARY KEY)").ok());
  auto insert = db->Prepare("INSERT INTO u (k) VALUES (?)");
  ASSERT_TRUE(insert.ok());
  // A bind on a parameter that does not exist is reported by the following Run.
  absl::Status status = (*insert)->BindInt64(1, 1).BindInt64(2, 2).Run();
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr("parameter 2"));
  EXPECT_EQ(*db->QueryInt64("SELECT count(*) FROM u"), 0);
}

TEST(SqliteTest, TransactionRollsBackUnlessCommitted) {
  testing::TempDir dir;
  auto db = OpenOrDie(dir.File("t.db"));
  ASSERT_NE(db, nullptr);
  ASSERT_TRUE(db->Execute("CREATE TABLE t (k INTEGER PRIMARY KEY)").ok());
  {
    auto transaction = Transaction::Begin(*db, Transaction::Kind::kWrite);
    ASSERT_TRUE(transaction.ok());
    ASSERT_TRUE(db->Execute("INSERT INTO t VALUES (1)").ok());
  }
  EXPECT_EQ(*db->QueryInt64("SELECT count(*) FROM t"), 0);
  {
    auto transaction = Transaction::Begin(*db, Transaction::Kind::kWrite);
    ASSERT_TRUE(transaction.ok());
    ASSERT_TRUE(db->Execute("INSERT INTO t VALUES (2)").ok());
    ASSERT_TRUE(transaction->Commit().ok());
    EXPECT_FALSE(transaction->Commit().ok());
  }
  EXPECT_EQ(*db->QueryInt64("SELECT count(*) FROM t"), 1);
}

TEST(SqliteTest, LockedDatabaseIsUnavailableAfterTheBusyTimeout) {
  testing::TempDir dir;
  const std::string path = dir.File("t.db");
  auto first = OpenOrDie(path);
  auto second = Connection::Open(path, Connection::Mode::kReadWriteCreate, 50);
  ASSERT_NE(first, nullptr);
  ASSERT_TRUE(second.ok());
  ASSERT_TRUE(first->Execute("PRAGMA journal_mode = WAL; CREATE TABLE t (k INTEGER)").ok());
  auto held = Transaction::Begin(*first, Transaction::Kind::kWrite);
  ASSERT_TRUE(held.ok());
  auto blocked = Transaction::Begin(**second, Transaction::Kind::kWrite);
  EXPECT_EQ(blocked.status().code(), absl::StatusCode::kUnavailable) << blocked.status();
}

}  // namespace
}  // namespace motionq::storage::internal
