// A thin RAII layer over SQLite's C API (Debian's libsqlite3): a connection, prepared
// statements with typed binding, and transactions. Every failure is a StoreError naming the
// database file and SQLite's message.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace ncsmac::store {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SqliteDatabase;

class SqliteStatement {
 public:
  SqliteStatement(SqliteDatabase& database, const std::string& sql);
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;
  SqliteStatement(SqliteStatement&& other) noexcept;
  SqliteStatement& operator=(SqliteStatement&&) = delete;
  ~SqliteStatement();

  // Parameters are 1-based, as in SQLite. A NaN double binds as NULL.
  SqliteStatement& bind(int index, double value);
  SqliteStatement& bind(int index, std::int64_t value);
  SqliteStatement& bind(int index, const std::string& value);
  SqliteStatement& bind_null(int index);
  SqliteStatement& bind_blob(int index, std::span<const double> values);  // little-endian f64

  // Steps once: true while a row is available.
  bool step();
  // Steps to the end (for statements without rows) and resets for reuse.
  void run();
  void reset();

  int column_count() const;
  std::string column_name(int index) const;
  bool column_is_null(int index) const;
  double column_double(int index) const;  // NULL → NaN
  std::int64_t column_int(int index) const;
  std::string column_text(int index) const;

 private:
  SqliteDatabase* database_;
  sqlite3_stmt* statement_ = nullptr;
};

class SqliteDatabase {
 public:
  // ":memory:" for a database that lives as long as this object.
  explicit SqliteDatabase(const std::string& path);
  SqliteDatabase(const SqliteDatabase&) = delete;
  SqliteDatabase& operator=(const SqliteDatabase&) = delete;
  ~SqliteDatabase();

  void execute(const std::string& sql);
  SqliteStatement prepare(const std::string& sql) { return SqliteStatement(*this, sql); }
  std::int64_t scalar_int(const std::string& sql);

  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& what) const;
  sqlite3* handle() { return handle_; }

 private:
  std::string path_;
  sqlite3* handle_ = nullptr;
};

// BEGIN IMMEDIATE … COMMIT; rolls back when left without commit() (an exception).
class SqliteTransaction {
 public:
  explicit SqliteTransaction(SqliteDatabase& database);
  SqliteTransaction(const SqliteTransaction&) = delete;
  SqliteTransaction& operator=(const SqliteTransaction&) = delete;
  ~SqliteTransaction();
  void commit();

 private:
  SqliteDatabase& database_;
  bool open_ = true;
};

}  // namespace ncsmac::store
