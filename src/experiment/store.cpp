#include "experiment/store.h"

#include <filesystem>
#include <map>

#include "core/errors.h"

namespace nctd::experiment {

namespace {

using nlohmann::json;

const char* kSchema = R"(
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS cells (
  method TEXT NOT NULL, instance TEXT NOT NULL, run INTEGER NOT NULL,
  set_label TEXT NOT NULL, users INTEGER NOT NULL, method_name TEXT NOT NULL, seed TEXT NOT NULL,
  options TEXT NOT NULL, status TEXT NOT NULL, feasible INTEGER NOT NULL,
  objective REAL NOT NULL, mean_ot REAL NOT NULL, max_ot REAL NOT NULL, ot REAL NOT NULL,
  seconds REAL NOT NULL, iterations INTEGER NOT NULL, stop_reason TEXT NOT NULL, plan TEXT NOT NULL,
  machine TEXT NOT NULL, nctd_commit TEXT NOT NULL, finished_at TEXT NOT NULL,
  PRIMARY KEY (method, instance, run));
CREATE TABLE IF NOT EXISTS curve (
  method TEXT NOT NULL, instance TEXT NOT NULL, run INTEGER NOT NULL,
  seq INTEGER NOT NULL, seconds REAL NOT NULL, objective REAL NOT NULL, bound REAL NOT NULL,
  PRIMARY KEY (method, instance, run, seq));
)";

class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      throw InternalError(std::string("sqlite prepare: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& text(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& integer(int i, int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Statement& real(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  bool step() {  // true: a row
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw InternalError(std::string("sqlite step: ") + sqlite3_errmsg(db_));
  }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  std::string column_text(int i) const {
    const unsigned char* t = sqlite3_column_text(s_, i);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  int64_t column_int(int i) const { return sqlite3_column_int64(s_, i); }
  double column_real(int i) const { return sqlite3_column_double(s_, i); }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

std::string meta_value(sqlite3* db, const std::string& key) {
  Statement s(db, "SELECT value FROM meta WHERE key = ?");
  s.text(1, key);
  return s.step() ? s.column_text(0) : "";
}

}  // namespace

std::string first_difference(const json& a, const json& b, const std::string& path) {
  // Numbers compare by value (a stored 2 reads back unsigned, a built one signed).
  if (a.is_number() && b.is_number()) return a == b ? "" : path;
  if (a.type() != b.type()) return path.empty() ? "(the whole configuration)" : path;
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string p = path.empty() ? it.key() : path + "." + it.key();
      if (!b.contains(it.key())) return p;
      const std::string d = first_difference(it.value(), b[it.key()], p);
      if (!d.empty()) return d;
    }
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key())) return path.empty() ? it.key() : path + "." + it.key();
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return path + " (its length)";
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string d = first_difference(a[i], b[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : (path.empty() ? "(the whole configuration)" : path);
}

void Store::open(const std::string& path) {
  path_ = path;
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(path, "cannot open the campaign database (" + why + ")");
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    exec("PRAGMA journal_mode=WAL");
    exec(kSchema);
  } catch (const InternalError&) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(path, "not a campaign database (SQLite refused the schema)");
  }
}

Store::Store(const std::string& path, const json& config) {
  open(path);
  const std::string format = meta_value(db_, "format");
  if (format.empty()) {
    exec("BEGIN");
    Statement s(db_, "INSERT INTO meta(key, value) VALUES (?, ?)");
    s.text(1, "format").text(2, kStoreFormat).step();
    s.reset();
    s.text(1, "config").text(2, config.dump()).step();
    exec("COMMIT");
    config_ = config;
    return;
  }
  if (format != kStoreFormat) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(path, "a database of format " + format + ", not " + kStoreFormat);
  }
  config_ = json::parse(meta_value(db_, "config"));
  const std::string diff = first_difference(config_, config);
  if (!diff.empty()) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(path, "holds a campaign with another configuration (first difference: " + diff +
                               "); use another database file");
  }
}

Store::Store(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "no such campaign database");
  open(path);
  if (meta_value(db_, "format") != kStoreFormat) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(path, std::string("not a campaign database (") + kStoreFormat + ")");
  }
  config_ = json::parse(meta_value(db_, "config"));
}

Store::~Store() {
  if (db_) sqlite3_close(db_);
}

void Store::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err ? err : "?";
    sqlite3_free(err);
    throw InternalError("sqlite: " + why + " (" + path_ + ")");
  }
}

std::set<CellKey> Store::finished() const {
  std::set<CellKey> keys;
  Statement s(db_, "SELECT method, instance, run FROM cells");
  while (s.step()) keys.emplace(s.column_text(0), s.column_text(1), static_cast<int>(s.column_int(2)));
  return keys;
}

void Store::add(const CellRow& r) {
  exec("BEGIN IMMEDIATE");
  try {
    Statement there(db_, "SELECT 1 FROM cells WHERE method = ? AND instance = ? AND run = ?");
    there.text(1, r.method).text(2, r.instance).integer(3, r.run);
    if (there.step())
      throw InputError(
          path_, "cell (" + r.method + ", " + r.instance + ", run " + std::to_string(r.run) + ") is there already");
    Statement s(db_, "INSERT INTO cells VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    s.text(1, r.method).text(2, r.instance).integer(3, r.run).text(4, r.set).integer(5, r.users);
    s.text(6, r.method_name).text(7, r.seed).text(8, r.options.dump()).text(9, r.status).integer(10, r.feasible);
    s.real(11, r.objective).real(12, r.mean_ot).real(13, r.max_ot).real(14, r.ot).real(15, r.seconds);
    s.integer(16, r.iterations).text(17, r.stop_reason).text(18, r.plan).text(19, r.machine).text(20, r.commit);
    s.text(21, r.finished_at);
    s.step();
    Statement c(db_, "INSERT INTO curve VALUES (?, ?, ?, ?, ?, ?, ?)");
    for (size_t i = 0; i < r.curve.size(); ++i) {
      c.text(1, r.method).text(2, r.instance).integer(3, r.run).integer(4, static_cast<int64_t>(i));
      c.real(5, r.curve[i].seconds).real(6, r.curve[i].objective).real(7, r.curve[i].bound);
      c.step();
      c.reset();
    }
    exec("COMMIT");
  } catch (...) {
    exec("ROLLBACK");
    throw;
  }
}

std::vector<CellRow> Store::rows() const {
  std::vector<CellRow> out;
  Statement s(db_,
              "SELECT method, instance, run, set_label, users, method_name, seed, options, status, feasible, "
              "objective, mean_ot, max_ot, ot, seconds, iterations, stop_reason, plan, machine, nctd_commit, "
              "finished_at FROM cells ORDER BY rowid");
  while (s.step()) {
    CellRow r;
    r.method = s.column_text(0);
    r.instance = s.column_text(1);
    r.run = static_cast<int>(s.column_int(2));
    r.set = s.column_text(3);
    r.users = static_cast<int>(s.column_int(4));
    r.method_name = s.column_text(5);
    r.seed = s.column_text(6);
    r.options = json::parse(s.column_text(7));
    r.status = s.column_text(8);
    r.feasible = s.column_int(9) != 0;
    r.objective = s.column_real(10);
    r.mean_ot = s.column_real(11);
    r.max_ot = s.column_real(12);
    r.ot = s.column_real(13);
    r.seconds = s.column_real(14);
    r.iterations = static_cast<long>(s.column_int(15));
    r.stop_reason = s.column_text(16);
    r.plan = s.column_text(17);
    r.machine = s.column_text(18);
    r.commit = s.column_text(19);
    r.finished_at = s.column_text(20);
    out.push_back(std::move(r));
  }
  Statement c(db_,
              "SELECT seconds, objective, bound FROM curve WHERE method = ? AND instance = ? AND run = ? "
              "ORDER BY seq");
  for (CellRow& r : out) {
    c.text(1, r.method).text(2, r.instance).integer(3, r.run);
    while (c.step()) r.curve.push_back({c.column_real(0), c.column_real(1), c.column_real(2)});
    c.reset();
  }
  return out;
}

int merge_stores(const std::vector<std::string>& inputs, const std::string& output, bool force) {
  if (inputs.empty()) throw InputError("--merge", "no input databases");
  std::error_code ec;
  if (std::filesystem::exists(output, ec)) {
    if (!force) throw InputError(output, "exists; use --force to replace it");
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(output + suffix, ec);
  }
  std::vector<std::vector<CellRow>> all;
  json config;
  for (size_t i = 0; i < inputs.size(); ++i) {
    const Store in(inputs[i]);
    if (i == 0) config = in.config();
    const std::string diff = first_difference(config, in.config());
    if (!diff.empty())
      throw InputError(inputs[i], "another configuration than " + inputs[0] + " (first difference: " + diff + ")");
    all.push_back(in.rows());
  }
  std::map<CellKey, std::pair<size_t, const CellRow*>> seen;
  for (size_t i = 0; i < all.size(); ++i)
    for (const CellRow& r : all[i]) {
      const CellKey key{r.method, r.instance, r.run};
      if (auto it = seen.find(key); it != seen.end())
        throw InputError(inputs[i], "cell (" + r.method + ", " + r.instance + ", run " + std::to_string(r.run) +
                                        ") is also in " + inputs[it->second.first] + ": shards must be disjoint");
      seen[key] = {i, &r};
    }
  const std::string temp = output + ".merging";
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(temp + suffix, ec);
  int cells = 0;
  {
    Store out(temp, config);
    for (const auto& rows : all)
      for (const CellRow& r : rows) {
        out.add(r);
        ++cells;
      }
  }
  std::filesystem::rename(temp, output, ec);
  if (ec) throw InputError(output, "cannot write: " + ec.message());
  return cells;
}

}  // namespace nctd::experiment
