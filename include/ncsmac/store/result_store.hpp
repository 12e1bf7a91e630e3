// The result store of one experiment: an SQLite database with the scenario, its sweep points
// and every finished repetition (schema: docs/results-store.md; its KPI columns and `kpis`
// table follow sim::kRepetitionKpis and sim::kLoopKpis). Each repetition is one
// transaction, so a killed run leaves a consistent store and a rerun resumes where it stopped.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ncsmac/core/step.hpp"
#include "ncsmac/sim/run_result.hpp"
#include "ncsmac/store/sqlite_database.hpp"

namespace ncsmac::store {

inline constexpr int kSchemaVersion = 3;

struct ExperimentRecord {
  std::string name;
  std::string description;
  std::string file;
  std::string scenario_text;
  std::vector<std::string> overrides;  // --set, in order
  std::uint64_t seed = 1;
};

// FNV-1a 64 of the scenario text and each override (separated so that moving text between
// them changes the hash), as 16 hex digits.
std::string scenario_hash(const std::string& scenario_text, const std::vector<std::string>& overrides);

struct LoopClassRecord {
  std::string name;
  std::size_t state_dimension = 0;
  std::size_t input_dimension = 0;
  double spectral_radius = 0;
  double noise_trace = 0;
  std::vector<double> mse;   // index Δ − 1
  std::vector<double> nmse;  // index Δ − 1
};

struct PointRecord {
  std::size_t point_id = 0;
  std::string label;
  std::vector<std::pair<std::string, std::string>> parameters;  // key, value text unquoted
  std::string protocol;
  std::string metric;
  std::string preset;
  std::size_t loops = 0;
  std::size_t repetitions = 0;
  // run.divergence_threshold: the squared state norm above which its repetitions diverged.
  // NaN (stored as NULL) for a point that failed before it had a scenario.
  double divergence_threshold = std::numeric_limits<double>::quiet_NaN();
  std::vector<LoopClassRecord> classes;
  std::vector<std::pair<std::string, double>> theory;  // quantity, value
};

struct StoredPoint {
  std::size_t point_id = 0;
  std::string label;
  std::string protocol;
  std::size_t loops = 0;
  std::size_t repetitions = 0;  // asked for
  std::size_t finished = 0;
  std::string status;
  std::string error;
  double divergence_threshold = std::numeric_limits<double>::quiet_NaN();  // NULL: NaN
};

// Steps [first, last] of a trace are stored.
struct StepRange {
  Step first = 0;
  Step last = 0;
};

class ResultStore {
 public:
  // Opens `path` (creating it and its schema when new). An existing store must have been made
  // for the same experiment: same scenario hash; a different one is a StoreError that names
  // the file and both hashes, and nothing in it is touched.
  ResultStore(const std::string& path, const ExperimentRecord& experiment);
  // Opens an existing store to read it (StoreError if it is not one).
  explicit ResultStore(const std::string& path);

  // Records a point the first time; on a resume keeps what is finished and sets a failed
  // point back to pending (it is tried again).
  void add_point(const PointRecord& point);
  std::vector<std::uint64_t> finished_repetitions(std::size_t point_id);
  // One finished repetition, with its loops and its traces cut to `trace_steps`, in one
  // transaction; the point becomes done with its last repetition.
  void add_repetition(std::size_t point_id, const sim::RunResult& result, StepRange trace_steps);
  void mark_failed(std::size_t point_id, const std::string& error);

  ExperimentRecord experiment();
  std::string stored_hash();
  std::vector<StoredPoint> points();
  // One network KPI column of `repetitions` (a name in sim::kRepetitionKpis, e.g. "mean_aoi";
  // StoreError listing them otherwise) of a point, by repetition.
  std::vector<double> repetition_column(std::size_t point_id, const std::string& column);
  // The rows of "points", "repetitions" or "loops" as CSV (with the point's label, protocol
  // and N on every row), header first.
  void write_csv(const std::string& table, std::ostream& out);

  SqliteDatabase& database() { return database_; }

 private:
  void create_schema(const ExperimentRecord& experiment);
  SqliteDatabase database_;
};

}  // namespace ncsmac::store
