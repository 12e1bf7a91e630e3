#include "ncsmac/store/result_store.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>
#include <ostream>
#include <variant>

#include "ncsmac/mac/protocol_registry.hpp"
#include "ncsmac/sim/run_kpis.hpp"
#include "ncsmac/version.hpp"

namespace ncsmac::store {
namespace {

// The tables besides the KPI tables (repetitions, loop_results), which schema_sql() adds.
constexpr const char* kFixedSchema = R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE experiment (
  id INTEGER PRIMARY KEY CHECK (id = 1), name TEXT, description TEXT, file TEXT,
  scenario_text TEXT, overrides TEXT, scenario_hash TEXT NOT NULL, seed INTEGER,
  software_version TEXT, created_utc TEXT);
CREATE TABLE points (
  point_id INTEGER PRIMARY KEY, label TEXT NOT NULL, protocol TEXT, metric TEXT, loops INTEGER,
  preset TEXT, repetitions INTEGER, divergence_threshold REAL, status TEXT NOT NULL, error TEXT);
CREATE TABLE point_parameters (
  point_id INTEGER NOT NULL, key TEXT NOT NULL, value TEXT, PRIMARY KEY (point_id, key));
CREATE TABLE kpis (
  table_name TEXT NOT NULL, name TEXT NOT NULL, unit TEXT NOT NULL, meaning TEXT NOT NULL,
  PRIMARY KEY (table_name, name));
CREATE TABLE protocols (
  name TEXT PRIMARY KEY, label TEXT NOT NULL, mechanism TEXT NOT NULL, scheduled INTEGER NOT NULL,
  policy TEXT NOT NULL, description TEXT NOT NULL);
CREATE TABLE loop_classes (
  point_id INTEGER NOT NULL, class TEXT NOT NULL, state_dimension INTEGER,
  input_dimension INTEGER, spectral_radius REAL, noise_trace REAL, PRIMARY KEY (point_id, class));
CREATE TABLE error_model (
  point_id INTEGER NOT NULL, class TEXT NOT NULL, age INTEGER NOT NULL, mse REAL, nmse REAL,
  PRIMARY KEY (point_id, class, age));
CREATE TABLE theory (
  point_id INTEGER NOT NULL, quantity TEXT NOT NULL, value REAL, PRIMARY KEY (point_id, quantity));
CREATE TABLE traces (
  point_id INTEGER NOT NULL, repetition INTEGER NOT NULL, loop INTEGER NOT NULL,
  first_step INTEGER, steps INTEGER, state_dimension INTEGER, input_dimension INTEGER,
  age BLOB, state BLOB, estimate BLOB, input BLOB, PRIMARY KEY (point_id, repetition, loop));
)sql";

// A KPI table: its key and text columns, then one column per KPI (REAL or INTEGER).
struct KpiTable {
  const char* name;
  const char* key_columns;   // with types
  const char* text_columns;  // with types
  const char* primary_key;
};
constexpr KpiTable kRepetitionsTable{"repetitions",
                                     "point_id INTEGER NOT NULL, repetition INTEGER NOT NULL",
                                     "divergence TEXT", "point_id, repetition"};
constexpr KpiTable kLoopResultsTable{
    "loop_results", "point_id INTEGER NOT NULL, repetition INTEGER NOT NULL, loop INTEGER NOT NULL",
    "class TEXT", "point_id, repetition, loop"};

template <typename Record, std::size_t N>
std::string create_kpi_table(const KpiTable& table, const std::array<Kpi<Record>, N>& kpis) {
  std::string sql = fmt::format("CREATE TABLE {} (\n  {}, {}", table.name, table.key_columns, table.text_columns);
  for (const Kpi<Record>& kpi : kpis) sql += fmt::format(", {} {}", kpi.name, kpi.is_count() ? "INTEGER" : "REAL");
  return sql + fmt::format(", PRIMARY KEY ({}));\n", table.primary_key);
}

std::string schema_sql() {
  return kFixedSchema + create_kpi_table(kRepetitionsTable, sim::kRepetitionKpis) +
         create_kpi_table(kLoopResultsTable, sim::kLoopKpis);
}

// INSERT OR REPLACE of a row: the `fixed` columns (key and text), then the KPIs, by name.
template <typename Record, std::size_t N>
std::string insert_kpi_row(const std::string& table, const std::vector<std::string>& fixed,
                           const std::array<Kpi<Record>, N>& kpis) {
  std::vector<std::string> columns = fixed;
  for (const Kpi<Record>& kpi : kpis) columns.emplace_back(kpi.name);
  const std::vector<std::string> parameters(columns.size(), "?");
  return fmt::format("INSERT OR REPLACE INTO {} ({}) VALUES ({})", table, fmt::join(columns, ", "),
                     fmt::join(parameters, ", "));
}

// Binds the record's KPIs to parameters first, first + 1, ... (a NaN binds as NULL).
template <typename Record, std::size_t N>
void bind_kpis(SqliteStatement& statement, int first, const std::array<Kpi<Record>, N>& kpis,
               const Record& record) {
  for (std::size_t i = 0; i < N; ++i) {
    std::visit([&](auto read) { statement.bind(first + static_cast<int>(i), read(record)); }, kpis[i].read);
  }
}

// The protocol registry (mac/protocol_registry.hpp), so that a store names every protocol it
// may hold with its label and mechanism, for tools that read only the store.
void insert_protocols(SqliteDatabase& database) {
  auto row = database.prepare("INSERT INTO protocols VALUES (?, ?, ?, ?, ?, ?)");
  for (const mac::ProtocolInfo& protocol : mac::registered_protocols()) {
    row.bind(1, std::string(protocol.name))
        .bind(2, std::string(protocol.label))
        .bind(3, std::string(mac::name(protocol.mechanism)))
        .bind(4, static_cast<std::int64_t>(mac::is_scheduled(protocol.mechanism) ? 1 : 0))
        .bind(5, std::string(protocol.policy))
        .bind(6, std::string(protocol.description))
        .run();
  }
}

template <typename Record, std::size_t N>
void insert_kpi_definitions(SqliteDatabase& database, const std::string& table,
                            const std::array<Kpi<Record>, N>& kpis) {
  auto row = database.prepare("INSERT INTO kpis VALUES (?, ?, ?, ?)");
  for (const Kpi<Record>& kpi : kpis) {
    row.bind(1, table)
        .bind(2, std::string(kpi.name))
        .bind(3, std::string(kpi.unit))
        .bind(4, std::string(kpi.meaning))
        .run();
  }
}

// The KPI names of `table` in the store's `kpis` table, in column order.
std::vector<std::string> stored_kpi_names(SqliteDatabase& database, const std::string& table) {
  auto statement = database.prepare("SELECT name FROM kpis WHERE table_name = ? ORDER BY rowid");
  statement.bind(1, table);
  std::vector<std::string> names;
  while (statement.step()) names.push_back(statement.column_text(0));
  return names;
}

template <typename Record, std::size_t N>
std::vector<std::string> kpi_names(const std::array<Kpi<Record>, N>& kpis) {
  std::vector<std::string> names;
  for (const Kpi<Record>& kpi : kpis) names.emplace_back(kpi.name);
  return names;
}

std::string utc_now() {
  const auto now = std::chrono::floor<std::chrono::seconds>(std::chrono::system_clock::now());
  return fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", now);
}

void configure(SqliteDatabase& database) {
  // WAL keeps readers (a report) and the writer apart; NORMAL sync is durable across a
  // killed process (only a power loss may drop the last transactions).
  database.execute("PRAGMA journal_mode=WAL");
  database.execute("PRAGMA synchronous=NORMAL");
}

bool has_table(SqliteDatabase& database, const std::string& name) {
  auto statement = database.prepare("SELECT count(*) FROM sqlite_master WHERE type='table' AND name=?");
  statement.bind(1, name);
  statement.step();
  return statement.column_int(0) > 0;
}

void check_schema(SqliteDatabase& database) {
  if (!has_table(database, "meta") || !has_table(database, "experiment")) {
    throw StoreError(fmt::format("{}: not an ncsmac result store (no meta/experiment tables)", database.path()));
  }
  auto statement = database.prepare("SELECT value FROM meta WHERE key='schema_version'");
  const std::string version = statement.step() ? statement.column_text(0) : "";
  if (version != std::to_string(kSchemaVersion)) {
    throw StoreError(fmt::format(
        "{}: result store schema version \"{}\"; this ncsmac reads and writes version {} "
        "(docs/results-store.md); nothing was changed: run the experiment again into a new --db "
        "file (or remove this one), or read it with the ncsmac that wrote it",
        database.path(), version, kSchemaVersion));
  }
}

// A store of this schema version whose KPI columns are not this build's (another ncsmac made
// it): resuming would mix rows of two definitions, and reading it would miss columns.
void check_kpi_columns(SqliteDatabase& database) {
  const auto check = [&](const std::string& table, const std::vector<std::string>& wanted) {
    const std::vector<std::string> stored = stored_kpi_names(database, table);
    if (stored != wanted) {
      throw StoreError(fmt::format(
          "{}: the KPI columns of table {} ({}) are not this ncsmac's ({}): another ncsmac made "
          "it; nothing was changed: read it with that ncsmac, or run the experiment again into "
          "another --db (or remove the file to start over)",
          database.path(), table, fmt::join(stored, ", "), fmt::join(wanted, ", ")));
    }
  };
  check(kRepetitionsTable.name, kpi_names(sim::kRepetitionKpis));
  check(kLoopResultsTable.name, kpi_names(sim::kLoopKpis));
}

}  // namespace

std::string scenario_hash(const std::string& scenario_text, const std::vector<std::string>& overrides) {
  std::uint64_t hash = 14695981039346656037ULL;
  const auto feed = [&](const std::string& text) {
    for (const unsigned char c : text) {
      hash ^= c;
      hash *= 1099511628211ULL;
    }
    hash ^= 0xff;  // a separator no UTF-8 text contains
    hash *= 1099511628211ULL;
  };
  feed(scenario_text);
  for (const std::string& o : overrides) feed(o);
  return fmt::format("{:016x}", hash);
}

namespace {

// A new store's folder is made as needed (results/paper/x.sqlite on a fresh clone).
const std::string& with_parent_folder(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ignored;  // opening reports a folder that cannot be made
  if (path != ":memory:" && !parent.empty()) std::filesystem::create_directories(parent, ignored);
  return path;
}

}  // namespace

ResultStore::ResultStore(const std::string& path, const ExperimentRecord& experiment)
    : database_(with_parent_folder(path)) {
  configure(database_);
  if (!has_table(database_, "meta")) {
    create_schema(experiment);
    return;
  }
  check_schema(database_);
  check_kpi_columns(database_);
  const std::string stored = stored_hash();
  const std::string wanted = scenario_hash(experiment.scenario_text, experiment.overrides);
  if (stored != wanted) {
    throw StoreError(fmt::format(
        "{}: holds results of a different scenario or --set list (stored hash {}, this run {}); "
        "nothing was changed: pass another --db or remove the file to start over",
        path, stored, wanted));
  }
}

ResultStore::ResultStore(const std::string& path) : database_(path) {
  check_schema(database_);
  check_kpi_columns(database_);
}

void ResultStore::create_schema(const ExperimentRecord& experiment) {
  SqliteTransaction transaction(database_);
  database_.execute(schema_sql());
  insert_kpi_definitions(database_, kRepetitionsTable.name, sim::kRepetitionKpis);
  insert_kpi_definitions(database_, kLoopResultsTable.name, sim::kLoopKpis);
  insert_protocols(database_);
  auto meta = database_.prepare("INSERT INTO meta VALUES (?, ?)");
  meta.bind(1, std::string("schema_version")).bind(2, std::to_string(kSchemaVersion)).run();
  meta.bind(1, std::string("software_version")).bind(2, std::string(kVersionAndRevision)).run();
  auto row = database_.prepare("INSERT INTO experiment VALUES (1, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  row.bind(1, experiment.name)
      .bind(2, experiment.description)
      .bind(3, experiment.file)
      .bind(4, experiment.scenario_text)
      .bind(5, nlohmann::json(experiment.overrides).dump())
      .bind(6, scenario_hash(experiment.scenario_text, experiment.overrides))
      .bind(7, static_cast<std::int64_t>(experiment.seed))
      .bind(8, std::string(kVersionAndRevision))
      .bind(9, utc_now())
      .run();
  transaction.commit();
}

std::string ResultStore::stored_hash() {
  auto statement = database_.prepare("SELECT scenario_hash FROM experiment WHERE id = 1");
  return statement.step() ? statement.column_text(0) : "";
}

ExperimentRecord ResultStore::experiment() {
  auto statement = database_.prepare(
      "SELECT name, description, file, scenario_text, overrides, seed FROM experiment WHERE id = 1");
  ExperimentRecord record;
  if (!statement.step()) return record;
  record.name = statement.column_text(0);
  record.description = statement.column_text(1);
  record.file = statement.column_text(2);
  record.scenario_text = statement.column_text(3);
  record.overrides = nlohmann::json::parse(statement.column_text(4)).get<std::vector<std::string>>();
  record.seed = static_cast<std::uint64_t>(statement.column_int(5));
  return record;
}

void ResultStore::add_point(const PointRecord& point) {
  SqliteTransaction transaction(database_);
  const auto id = static_cast<std::int64_t>(point.point_id);
  auto existing = database_.prepare("SELECT status FROM points WHERE point_id = ?");
  existing.bind(1, id);
  if (existing.step()) {
    if (existing.column_text(0) == "failed") {
      auto retry = database_.prepare("UPDATE points SET status = 'pending', error = NULL WHERE point_id = ?");
      retry.bind(1, id).run();
    }
    transaction.commit();
    return;
  }
  auto row = database_.prepare("INSERT INTO points VALUES (?, ?, ?, ?, ?, ?, ?, ?, 'pending', NULL)");
  row.bind(1, id)
      .bind(2, point.label)
      .bind(3, point.protocol)
      .bind(4, point.metric)
      .bind(5, static_cast<std::int64_t>(point.loops))
      .bind(6, point.preset)
      .bind(7, static_cast<std::int64_t>(point.repetitions))
      .bind(8, point.divergence_threshold)
      .run();
  auto parameter = database_.prepare("INSERT INTO point_parameters VALUES (?, ?, ?)");
  for (const auto& [key, value] : point.parameters) parameter.bind(1, id).bind(2, key).bind(3, value).run();
  auto loop_class = database_.prepare("INSERT INTO loop_classes VALUES (?, ?, ?, ?, ?, ?)");
  auto error_model = database_.prepare("INSERT INTO error_model VALUES (?, ?, ?, ?, ?)");
  for (const LoopClassRecord& c : point.classes) {
    loop_class.bind(1, id)
        .bind(2, c.name)
        .bind(3, static_cast<std::int64_t>(c.state_dimension))
        .bind(4, static_cast<std::int64_t>(c.input_dimension))
        .bind(5, c.spectral_radius)
        .bind(6, c.noise_trace)
        .run();
    for (std::size_t k = 0; k < c.mse.size(); ++k) {
      error_model.bind(1, id)
          .bind(2, c.name)
          .bind(3, static_cast<std::int64_t>(k + 1))
          .bind(4, c.mse[k])
          .bind(5, c.nmse[k])
          .run();
    }
  }
  auto theory = database_.prepare("INSERT INTO theory VALUES (?, ?, ?)");
  for (const auto& [quantity, value] : point.theory) theory.bind(1, id).bind(2, quantity).bind(3, value).run();
  transaction.commit();
}

std::vector<std::uint64_t> ResultStore::finished_repetitions(std::size_t point_id) {
  auto statement = database_.prepare("SELECT repetition FROM repetitions WHERE point_id = ? ORDER BY repetition");
  statement.bind(1, static_cast<std::int64_t>(point_id));
  std::vector<std::uint64_t> result;
  while (statement.step()) result.push_back(static_cast<std::uint64_t>(statement.column_int(0)));
  return result;
}

void ResultStore::add_repetition(std::size_t point_id, const sim::RunResult& result, StepRange trace_steps) {
  const auto id = static_cast<std::int64_t>(point_id);
  const auto repetition = static_cast<std::int64_t>(result.repetition);
  SqliteTransaction transaction(database_);
  auto row = database_.prepare(insert_kpi_row(kRepetitionsTable.name, {"point_id", "repetition", "divergence"},
                                              sim::kRepetitionKpis));
  row.bind(1, id).bind(2, repetition);
  if (result.diverged) {
    row.bind(3, result.divergence);
  } else {
    row.bind_null(3);
  }
  bind_kpis(row, 4, sim::kRepetitionKpis, result);
  row.run();

  auto loop = database_.prepare(
      insert_kpi_row(kLoopResultsTable.name, {"point_id", "repetition", "loop", "class"}, sim::kLoopKpis));
  for (std::size_t i = 0; i < result.loops.size(); ++i) {
    const sim::LoopResult& l = result.loops[i];
    loop.bind(1, id).bind(2, repetition).bind(3, static_cast<std::int64_t>(i + 1)).bind(4, l.class_name);
    bind_kpis(loop, 5, sim::kLoopKpis, l);
    loop.run();
  }

  // Traces: one row per loop, its steps in the range as flat arrays.
  struct Columns {
    Step first = -1;
    std::size_t steps = 0, state_dimension = 0, input_dimension = 0;
    std::vector<double> age, state, estimate, input;
  };
  std::vector<std::pair<std::uint16_t, Columns>> traces;
  for (const sim::TraceRow& r : result.trace) {
    if (r.step < trace_steps.first || r.step > trace_steps.last) continue;
    auto it = std::find_if(traces.begin(), traces.end(), [&](const auto& t) { return t.first == r.loop; });
    if (it == traces.end()) {
      traces.emplace_back(r.loop, Columns{r.step, 0, r.state.size(), r.input.size(), {}, {}, {}, {}});
      it = traces.end() - 1;
    }
    Columns& c = it->second;
    ++c.steps;
    c.age.push_back(static_cast<double>(r.age));
    c.state.insert(c.state.end(), r.state.begin(), r.state.end());
    c.estimate.insert(c.estimate.end(), r.estimate.begin(), r.estimate.end());
    c.input.insert(c.input.end(), r.input.begin(), r.input.end());
  }
  auto trace = database_.prepare("INSERT OR REPLACE INTO traces VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (const auto& [loop_id, c] : traces) {
    trace.bind(1, id)
        .bind(2, repetition)
        .bind(3, static_cast<std::int64_t>(loop_id))
        .bind(4, static_cast<std::int64_t>(c.first))
        .bind(5, static_cast<std::int64_t>(c.steps))
        .bind(6, static_cast<std::int64_t>(c.state_dimension))
        .bind(7, static_cast<std::int64_t>(c.input_dimension))
        .bind_blob(8, c.age)
        .bind_blob(9, c.state)
        .bind_blob(10, c.estimate)
        .bind_blob(11, c.input)
        .run();
  }
  auto done = database_.prepare(
      "UPDATE points SET status = 'done' WHERE point_id = ?1 AND repetitions <= "
      "(SELECT count(*) FROM repetitions WHERE point_id = ?1)");
  done.bind(1, id).run();
  transaction.commit();
}

void ResultStore::mark_failed(std::size_t point_id, const std::string& error) {
  auto statement = database_.prepare("UPDATE points SET status = 'failed', error = ? WHERE point_id = ?");
  statement.bind(1, error).bind(2, static_cast<std::int64_t>(point_id)).run();
}

std::vector<StoredPoint> ResultStore::points() {
  auto statement = database_.prepare(
      "SELECT p.point_id, p.label, p.protocol, p.loops, p.repetitions, p.status, p.error, "
      "(SELECT count(*) FROM repetitions r WHERE r.point_id = p.point_id), p.divergence_threshold "
      "FROM points p ORDER BY p.point_id");
  std::vector<StoredPoint> result;
  while (statement.step()) {
    StoredPoint p;
    p.point_id = static_cast<std::size_t>(statement.column_int(0));
    p.label = statement.column_text(1);
    p.protocol = statement.column_text(2);
    p.loops = static_cast<std::size_t>(statement.column_int(3));
    p.repetitions = static_cast<std::size_t>(statement.column_int(4));
    p.status = statement.column_text(5);
    p.error = statement.column_text(6);
    p.finished = static_cast<std::size_t>(statement.column_int(7));
    p.divergence_threshold = statement.column_double(8);
    result.push_back(std::move(p));
  }
  return result;
}

std::vector<double> ResultStore::repetition_column(std::size_t point_id, const std::string& column) {
  const auto& kpis = sim::kRepetitionKpis;
  if (std::none_of(kpis.begin(), kpis.end(), [&](const auto& kpi) { return kpi.name == column; })) {
    throw StoreError(fmt::format("{}: repetitions has no KPI column \"{}\"; allowed: {}", database_.path(), column,
                                 fmt::join(kpi_names(kpis), ", ")));
  }
  auto statement = database_.prepare(
      fmt::format("SELECT {} FROM repetitions WHERE point_id = ? ORDER BY repetition", column));
  statement.bind(1, static_cast<std::int64_t>(point_id));
  std::vector<double> values;
  while (statement.step()) values.push_back(statement.column_double(0));
  return values;
}

void ResultStore::write_csv(const std::string& table, std::ostream& out) {
  std::string sql;
  if (table == "points") {
    sql = "SELECT * FROM points ORDER BY point_id";
  } else if (table == "repetitions") {
    sql = "SELECT p.label, p.protocol, p.loops, r.* FROM repetitions r JOIN points p USING (point_id) "
          "ORDER BY r.point_id, r.repetition";
  } else if (table == "loops") {
    sql = "SELECT p.label, p.protocol, p.loops, l.* FROM loop_results l JOIN points p USING (point_id) "
          "ORDER BY l.point_id, l.repetition, l.loop";
  } else {
    throw StoreError(fmt::format("CSV export of \"{}\": allowed: points, repetitions, loops", table));
  }
  auto statement = database_.prepare(sql);
  const auto quoted = [](const std::string& text) {
    if (text.find_first_of(",\"\n") == std::string::npos) return text;
    std::string q = "\"";
    for (const char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  for (int c = 0; c < statement.column_count(); ++c) out << (c ? "," : "") << statement.column_name(c);
  out << '\n';
  while (statement.step()) {
    for (int c = 0; c < statement.column_count(); ++c) {
      out << (c ? "," : "");
      if (!statement.column_is_null(c)) out << quoted(statement.column_text(c));
    }
    out << '\n';
  }
}

}  // namespace ncsmac::store
