// The result store: schema, points, repetitions with loops and traces, resuming, refusing a
// different scenario, rollback, CSV.
#include "ncsmac/store/result_store.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <sstream>

#include "ncsmac/sim/run_kpis.hpp"
#include "ncsmac/version.hpp"

namespace ncsmac::store {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string temp_store() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto path = std::filesystem::temp_directory_path() /
                    (std::string("ncsmac_store_") + info->name() + ".sqlite");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  return path.string();
}

ExperimentRecord experiment(const std::string& text = "[network]\nloops = 3\n") {
  return ExperimentRecord{"demo", "a test", "demo.toml", text, {"run.repetitions=2"}, 7};
}

PointRecord point(std::size_t id, std::size_t repetitions = 2) {
  PointRecord p;
  p.point_id = id;
  p.label = "network.loops=" + std::to_string(id + 2);
  p.parameters = {{"network.loops", std::to_string(id + 2)}};
  p.protocol = "round_robin";
  p.metric = "nmse";
  p.preset = "lab";
  p.loops = id + 2;
  p.repetitions = repetitions;
  p.classes = {LoopClassRecord{"easy", 1, 1, 1.0, 1.0, {1, 2, 3}, {1, 2, 3}}};
  p.theory = {{"mean_aoi", 1.5 + 0.5 * static_cast<double>(id)}};
  return p;
}

sim::RunResult result(std::uint64_t repetition, double aoi) {
  sim::RunResult r;
  r.repetition = repetition;
  r.network.mean_aoi = aoi;
  r.network.mean_lqg_cost = std::numeric_limits<double>::infinity();
  r.loops.resize(2);
  r.loops[0].class_name = "easy";
  r.loops[0].delivery_share = 0.25;
  r.loops[1].class_name = "easy, \"quoted\"";
  r.loops[1].delivery_share = 0.75;
  for (Step step = 0; step < 5; ++step) {
    r.trace.push_back(sim::TraceRow{1, step, step + 1, {0.5 * static_cast<double>(step), 1.0}, {0.0, 2.0}, {-1.0}});
  }
  return r;
}

TEST(ResultStore, KeepsRepetitionsLoopsAndTracesAndMarksAPointDone) {
  const std::string path = temp_store();
  {
    ResultStore store(path, experiment());
    store.add_point(point(0));
    store.add_repetition(0, result(1, 2.5), {1, 3});
    EXPECT_EQ(store.points()[0].status, "pending");
    store.add_repetition(0, result(0, 1.5), {1, 3});
    EXPECT_EQ(store.points()[0].status, "done");
    EXPECT_THAT(store.finished_repetitions(0), ElementsAre(0u, 1u));
    EXPECT_THAT(store.repetition_column(0, "mean_aoi"), ElementsAre(1.5, 2.5));
    EXPECT_TRUE(std::isinf(store.repetition_column(0, "mean_lqg_cost")[0]));  // inf survives
    EXPECT_TRUE(std::isnan(store.repetition_column(0, "mean_poll_round_trip_ms")[0]));  // NULL
  }
  ResultStore reopened(path);
  EXPECT_EQ(reopened.experiment().name, "demo");
  EXPECT_THAT(reopened.experiment().overrides, ElementsAre("run.repetitions=2"));
  auto trace = reopened.database().prepare(
      "SELECT first_step, steps, state_dimension, state, input FROM traces WHERE repetition = 0");
  ASSERT_TRUE(trace.step());
  EXPECT_EQ(trace.column_int(0), 1);  // steps 1..3 of 0..4
  EXPECT_EQ(trace.column_int(1), 3);
  EXPECT_EQ(trace.column_int(2), 2);
  auto blob = reopened.database().prepare(
      "SELECT length(state), length(input) FROM traces WHERE repetition = 0");
  ASSERT_TRUE(blob.step());
  EXPECT_EQ(blob.column_int(0), 3 * 2 * 8);
  EXPECT_EQ(blob.column_int(1), 3 * 1 * 8);
  EXPECT_EQ(reopened.database().scalar_int("SELECT count(*) FROM loop_results"), 4);
  EXPECT_EQ(reopened.database().scalar_int("SELECT count(*) FROM error_model"), 3);
}

// Each point keeps the run.divergence_threshold its repetitions ran with (docs/divergence.md);
// a point that failed before it had a scenario has none (NULL).
TEST(ResultStore, KeepsEachPointsDivergenceThreshold) {
  const std::string path = temp_store();
  ResultStore store(path, experiment());
  PointRecord with = point(0);
  with.divergence_threshold = 2.5e8;
  store.add_point(with);
  PointRecord failed;
  failed.point_id = 1;
  failed.label = "bad";
  store.add_point(failed);
  EXPECT_EQ(store.points()[0].divergence_threshold, 2.5e8);
  EXPECT_TRUE(std::isnan(store.points()[1].divergence_threshold));
  EXPECT_EQ(store.database().scalar_int("SELECT count(*) FROM points WHERE divergence_threshold IS NULL"), 1);
}

// A store says which build wrote it: the version and the git commit (or "unknown").
TEST(ResultStore, RecordsTheVersionAndTheGitCommitOfTheBuild) {
  const std::string path = temp_store();
  ResultStore store(path, experiment());
  const std::string expected = std::string(kVersion) + " (git " + kSourceRevision + ")";
  EXPECT_EQ(std::string(kVersionAndRevision), expected);
  EXPECT_THAT(kSourceRevision, ::testing::MatchesRegex("unknown|[0-9a-f]{12}(-dirty)?"));
  auto meta = store.database().prepare("SELECT value FROM meta WHERE key = 'software_version'");
  ASSERT_TRUE(meta.step());
  EXPECT_EQ(meta.column_text(0), expected);
  auto row = store.database().prepare("SELECT software_version FROM experiment");
  ASSERT_TRUE(row.step());
  EXPECT_EQ(row.column_text(0), expected);
}

TEST(ResultStore, TraceBlobsAreLittleEndianDoublesInRowMajorOrder) {
  const std::string path = temp_store();
  ResultStore store(path, experiment());
  store.add_point(point(0));
  store.add_repetition(0, result(0, 1.0), {0, 4});
  auto statement = store.database().prepare("SELECT hex(state) FROM traces");
  ASSERT_TRUE(statement.step());
  const std::string hex = statement.column_text(0);
  // Row 1 (step 1) is (0.5, 1.0): 0.5 = 0x3FE0000000000000, little-endian bytes reversed.
  EXPECT_EQ(hex.substr(32, 16), "000000000000E03F");
  EXPECT_EQ(hex.substr(48, 16), "000000000000F03F");
}

TEST(ResultStore, ADifferentScenarioIsRefusedAndLeftUntouched) {
  const std::string path = temp_store();
  {
    ResultStore store(path, experiment());
    store.add_point(point(0));
    store.add_repetition(0, result(0, 1.0), {0, 4});
  }
  ExperimentRecord other = experiment();
  other.overrides.push_back("network.loops=5");
  EXPECT_THAT([&] { ResultStore refused(path, other); },
              ::testing::ThrowsMessage<StoreError>(HasSubstr("holds results of a different scenario")));
  ResultStore same(path, experiment());
  EXPECT_EQ(same.finished_repetitions(0).size(), 1u);
}

TEST(ResultStore, AFailedPointIsTriedAgainOnResumeAndFinishedOnesStay) {
  const std::string path = temp_store();
  {
    ResultStore store(path, experiment());
    store.add_point(point(0));
    store.add_point(point(1));
    store.add_repetition(0, result(0, 1.0), {0, 4});
    store.mark_failed(1, "boom");
    EXPECT_EQ(store.points()[1].status, "failed");
    EXPECT_EQ(store.points()[1].error, "boom");
  }
  ResultStore resumed(path, experiment());
  resumed.add_point(point(0));
  resumed.add_point(point(1));
  EXPECT_EQ(resumed.points()[0].finished, 1u);
  EXPECT_EQ(resumed.points()[1].status, "pending");
  EXPECT_EQ(resumed.points()[1].error, "");
}

TEST(ResultStore, ATransactionLeftByAnExceptionRollsBack) {
  const std::string path = temp_store();
  ResultStore store(path, experiment());
  store.add_point(point(0));
  try {
    SqliteTransaction transaction(store.database());
    store.database().execute("DELETE FROM points");
    throw std::runtime_error("interrupted");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(store.points().size(), 1u);
}

TEST(ResultStore, CsvQuotesTextAndJoinsThePointsLabel) {
  const std::string path = temp_store();
  ResultStore store(path, experiment());
  store.add_point(point(0));
  store.add_repetition(0, result(0, 1.0), {0, 4});
  std::ostringstream csv;
  store.write_csv("loops", csv);
  EXPECT_THAT(csv.str(), HasSubstr("label,protocol,loops,point_id,repetition,loop,class"));
  EXPECT_THAT(csv.str(), HasSubstr("network.loops=2,round_robin,2,0,0,2,\"easy, \"\"quoted\"\"\""));
  EXPECT_THAT([&] { store.write_csv("secrets", csv); },
              ::testing::ThrowsMessage<StoreError>(HasSubstr("allowed: points, repetitions, loops")));
}

TEST(ResultStore, NotAStoreIsAClearError) {
  const std::string path = temp_store();
  { SqliteDatabase plain(path); plain.execute("CREATE TABLE x (a)"); }
  EXPECT_THAT([&] { ResultStore store(path); },
              ::testing::ThrowsMessage<StoreError>(HasSubstr("not an ncsmac result store")));
}

// The KPI tables follow sim::kRepetitionKpis and sim::kLoopKpis: a column of the KPI's kind
// per KPI, and the `kpis` table lists them, in column order, with their units and meanings.
template <std::size_t N, typename Record>
void expect_kpi_table(SqliteDatabase& database, const std::string& table,
                      const std::array<Kpi<Record>, N>& kpis) {
  std::map<std::string, std::string> types;
  auto info = database.prepare("SELECT name, type FROM pragma_table_info(?)");
  info.bind(1, table);
  while (info.step()) types[info.column_text(0)] = info.column_text(1);
  auto rows = database.prepare("SELECT name, unit, meaning FROM kpis WHERE table_name = ? ORDER BY rowid");
  rows.bind(1, table);
  for (const Kpi<Record>& kpi : kpis) {
    const std::string name(kpi.name);
    ASSERT_TRUE(types.contains(name)) << table << " has no column " << name;
    EXPECT_EQ(types[name], kpi.is_count() ? "INTEGER" : "REAL") << table << "." << name;
    ASSERT_TRUE(rows.step()) << "kpis has no row for " << table << "." << name;
    EXPECT_EQ(rows.column_text(0), name);
    EXPECT_EQ(rows.column_text(1), kpi.unit);
    EXPECT_EQ(rows.column_text(2), kpi.meaning);
  }
  EXPECT_FALSE(rows.step()) << "kpis lists more KPIs of " << table << " than the definition";
}

TEST(ResultStore, EveryKpiHasAColumnOfItsKindAndARowWithItsUnitInTheKpisTable) {
  ResultStore store(temp_store(), experiment());
  expect_kpi_table(store.database(), "repetitions", sim::kRepetitionKpis);
  expect_kpi_table(store.database(), "loop_results", sim::kLoopKpis);
}

TEST(ResultStore, StoresEveryKpiOfARepetitionAndItsLoopsAsReadByTheDefinition) {
  ResultStore store(temp_store(), experiment());
  store.add_point(point(0));
  sim::RunResult r = result(0, 2.25);
  r.network.max_aoi = 9;
  r.transmissions = 41;
  r.poll_round_trips = 3;
  r.mean_poll_round_trip_ms = 4.75;
  r.steps_simulated = 300;
  r.loops[1].half_duplex_losses = 5;
  r.loops[1].mean_nmse = 0.5;
  store.add_repetition(0, r, {0, 4});
  for (const auto& kpi : sim::kRepetitionKpis) {
    const std::string column(kpi.name);
    EXPECT_EQ(store.repetition_column(0, column), std::vector<double>{kpi.number(r)}) << column;
  }
  for (const auto& kpi : sim::kLoopKpis) {
    auto statement = store.database().prepare(
        fmt::format("SELECT {} FROM loop_results WHERE loop = 2", kpi.name));
    ASSERT_TRUE(statement.step());
    EXPECT_EQ(statement.column_double(0), kpi.number(r.loops[1])) << kpi.name;
  }
  EXPECT_THAT([&] { store.repetition_column(0, "class"); },
              ::testing::ThrowsMessage<StoreError>(HasSubstr("no KPI column \"class\"; allowed: mean_aoi")));
}

TEST(ResultStore, AStoreOfAnotherSchemaVersionIsRefusedWithWhatToDo) {
  const std::string path = temp_store();
  {
    ResultStore store(path, experiment());
    store.database().execute("UPDATE meta SET value = '1' WHERE key = 'schema_version'");
  }
  const auto refused = ::testing::ThrowsMessage<StoreError>(::testing::AllOf(
      HasSubstr(path), HasSubstr("schema version \"1\"; this ncsmac reads and writes version " +
                                 std::to_string(kSchemaVersion)),
      HasSubstr("into a new --db file")));
  EXPECT_THAT([&] { ResultStore resumed(path, experiment()); }, refused);
  EXPECT_THAT([&] { ResultStore read(path); }, refused);
}

// Neither resumed nor read (ncsmac report): another ncsmac made it.
TEST(ResultStore, AStoreWithOtherKpiColumnsIsNotResumedNorRead) {
  const std::string path = temp_store();
  {
    ResultStore store(path, experiment());
    store.database().execute("DELETE FROM kpis WHERE table_name = 'loop_results' AND name = 'link_losses'");
  }
  const auto refused = ::testing::ThrowsMessage<StoreError>(::testing::AllOf(
      HasSubstr(path), HasSubstr("the KPI columns of table loop_results"),
      HasSubstr("half_duplex_losses, delivery_share) are not this ncsmac's"),
      HasSubstr("another ncsmac made it")));
  EXPECT_THAT([&] { ResultStore resumed(path, experiment()); }, refused);
  EXPECT_THAT([&] { ResultStore read(path); }, refused);
}

TEST(ScenarioHash, DependsOnTextAndOverridesAndWhereTheyEnd) {
  EXPECT_EQ(scenario_hash("a", {"b"}), scenario_hash("a", {"b"}));
  EXPECT_NE(scenario_hash("a", {"b"}), scenario_hash("a", {"c"}));
  EXPECT_NE(scenario_hash("ab", {}), scenario_hash("a", {"b"}));
  EXPECT_EQ(scenario_hash("", {}).size(), 16u);
}

}  // namespace
}  // namespace ncsmac::store
