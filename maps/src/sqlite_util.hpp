#pragma once
// Thin RAII wrappers over sqlite3 for the map reader and writer (private to nav::maps).
#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "nav/core/input_error.hpp"
#include "nav/core/stop_request.hpp"

namespace nav::maps {

class Db {
 public:
  /// Opens `path` (or, with SQLITE_OPEN_URI in `flags`, the URI `open_name`; `path` is then the
  /// name errors give).
  Db(const std::string& path, int flags, const std::string& open_name = {}) : path_(path) {
    const std::string& name = open_name.empty() ? path : open_name;
    if (sqlite3_open_v2(name.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw InputError(path, 0, "cannot open: " + why);
    }
    // Every query is bounded: a signal (stopRequested) or a run over kMaxSteps virtual-machine
    // steps ends it (a hostile map's view over an endless recursive query, say).
    sqlite3_progress_handler(db_, kStepsPerCheck, &Db::onProgress, this);
    // No value (a geometry, a name) over 64 MiB: a hostile file cannot make one of any size.
    sqlite3_limit(db_, SQLITE_LIMIT_LENGTH, 64 << 20);
  }
  ~Db() { sqlite3_close(db_); }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;
  void exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string why = err ? err : "unknown error";
      sqlite3_free(err);
      throw InputError(path_, 0, why);
    }
  }
  sqlite3* get() const { return db_; }
  const std::string& path() const { return path_; }
  /// The error of the last failed call, with why a query was stopped when it was.
  std::string lastError() const {
    if (over_limit_) return "a query of the map ran over its limit (a hostile or broken file?)";
    if (stopped_) return "interrupted";
    return sqlite3_errmsg(db_);
  }

  /// Virtual-machine steps between two checks, and the most a connection may run.
  static constexpr int kStepsPerCheck = 100000;
  static constexpr long long kMaxSteps = 20000000000LL;

 private:
  static int onProgress(void* self) {
    auto* db = static_cast<Db*>(self);
    if (nav::stopRequested()) db->stopped_ = true;
    if (++db->checks_ > kMaxSteps / kStepsPerCheck) db->over_limit_ = true;
    return db->stopped_ || db->over_limit_ ? 1 : 0;
  }
  std::string path_;
  sqlite3* db_ = nullptr;
  long long checks_ = 0;
  bool stopped_ = false, over_limit_ = false;
};

class Stmt {
 public:
  Stmt(Db& db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db.get(), sql, -1, &s_, nullptr) != SQLITE_OK) {
      throw InputError(db.path(), 0, db.lastError());
    }
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& bind(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Stmt& bind(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Stmt& bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bindBlob(int i, const std::string& v) {
    sqlite3_bind_blob(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bindNull(int i) {
    sqlite3_bind_null(s_, i);
    return *this;
  }
  /// Runs an INSERT-like statement and resets it for the next binding.
  void step() {
    if (sqlite3_step(s_) != SQLITE_DONE) throw InputError(db_.path(), 0, db_.lastError());
    sqlite3_reset(s_);
  }
  /// Advances a query; false at its end.
  bool row() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw InputError(db_.path(), 0, db_.lastError());
  }
  std::int64_t int64(int c) const { return sqlite3_column_int64(s_, c); }
  double real(int c) const { return sqlite3_column_double(s_, c); }
  bool isNull(int c) const { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  std::string_view text(int c) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s_, c));
    return p ? std::string_view(p, static_cast<std::size_t>(sqlite3_column_bytes(s_, c)))
             : std::string_view();
  }
  std::string_view blob(int c) const {
    const auto* p = static_cast<const char*>(sqlite3_column_blob(s_, c));
    return p ? std::string_view(p, static_cast<std::size_t>(sqlite3_column_bytes(s_, c)))
             : std::string_view();
  }

 private:
  Db& db_;
  sqlite3_stmt* s_ = nullptr;
};

}  // namespace nav::maps
