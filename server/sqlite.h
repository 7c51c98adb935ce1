#pragma once
// Thin RAII wrappers over the SQLite C API: a connection, a prepared statement and an IMMEDIATE
// transaction that rolls back unless committed (after SQLiteCpp's Transaction).
//
// Threading: none of these objects is thread-safe. A Database is opened with SQLITE_OPEN_NOMUTEX
// and must be used by one thread at a time; JobStore guards each of its connections with a mutex.

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace demcal::server {

// Any SQLite failure. busy() is true for SQLITE_BUSY/SQLITE_LOCKED after busy_timeout expired
// (the HTTP layer answers 503 for those).
class StoreError : public std::runtime_error {
public:
    StoreError(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
    int code() const { return code_; }
    bool busy() const { return (code_ & 0xff) == SQLITE_BUSY || (code_ & 0xff) == SQLITE_LOCKED; }

private:
    int code_;
};

class Database {
public:
    explicit Database(const std::string& path, bool read_only = false);
    ~Database();
    Database(const Database&) = delete;
    Database& operator=(const Database&) = delete;

    // Runs one or more statements without results (PRAGMAs, DDL).
    void exec(const std::string& sql);
    sqlite3* handle() const { return db_; }
    [[noreturn]] void fail(int rc, std::string_view what) const;

private:
    sqlite3* db_ = nullptr;
};

class Statement {
public:
    Statement(Database& db, std::string_view sql);
    ~Statement();
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;

    // Binds by 1-based index.
    Statement& bind(int index, std::string_view text);
    Statement& bind(int index, const std::string& text) { return bind(index, std::string_view(text)); }
    Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
    Statement& bind(int index, std::int64_t value);
    Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
    Statement& bind(int index, double value);
    Statement& bind(int index, const std::optional<std::string>& text);
    Statement& bind_null(int index);

    // Steps once: true when a row is available, false when done.
    bool step();
    // Steps to completion, for statements without results.
    void run();
    void reset();

    bool is_null(int col) const;
    std::string text(int col) const;
    std::optional<std::string> opt_text(int col) const;
    std::int64_t int64(int col) const;
    int int32(int col) const { return static_cast<int>(int64(col)); }
    double real(int col) const;

private:
    Database& db_;
    sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE on construction (takes the write lock up front, so busy_timeout applies and a
// stale read snapshot can never fail the upgrade), ROLLBACK on destruction unless commit() ran.
class Transaction {
public:
    explicit Transaction(Database& db);
    ~Transaction();
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    void commit();

private:
    Database& db_;
    bool done_ = false;
};

}  // namespace demcal::server
