#include "testbed_timing_report.hpp"

#include <fmt/format.h>

namespace ncsmac::cli {

void print_timing_report(const TestbedTiming& timing, std::ostream& out) {
  out << fmt::format("testbed timing (real time, µs)\n  {:<38} {:>8} {:>10} {:>10} {:>10}\n",
                     "quantity", "count", "p50", "p99", "max");
  for (const auto& [name, samples] : timing.timings) {
    const testbed::TimingSummary s = samples.summary();
    out << fmt::format("  {:<38} {:>8} {:>10.1f} {:>10.1f} {:>10.1f}\n", name, s.count,
                       static_cast<double>(s.p50_ns) * 1e-3, static_cast<double>(s.p99_ns) * 1e-3,
                       static_cast<double>(s.max_ns) * 1e-3);
  }
  out << "testbed counters\n";
  for (const auto& [name, value] : timing.counters)
    out << fmt::format("  {:<38} {:>8}\n", name, value);
}

void store_timing(store::ResultStore& store, std::size_t point_id, std::uint64_t repetition,
                  const TestbedTiming& timing) {
  store::SqliteDatabase& db = store.database();
  db.execute(
      "CREATE TABLE IF NOT EXISTS testbed_timing (point_id INTEGER NOT NULL, repetition INTEGER "
      "NOT NULL, "
      "quantity TEXT NOT NULL, count INTEGER NOT NULL, p50_us REAL, p99_us REAL, max_us REAL, "
      "PRIMARY KEY (point_id, repetition, quantity))");
  db.execute(
      "CREATE TABLE IF NOT EXISTS testbed_counters (point_id INTEGER NOT NULL, repetition INTEGER "
      "NOT NULL, "
      "counter TEXT NOT NULL, value INTEGER NOT NULL, PRIMARY KEY (point_id, repetition, "
      "counter))");
  store::SqliteTransaction transaction(db);
  store::SqliteStatement row =
      db.prepare("INSERT OR REPLACE INTO testbed_timing VALUES (?, ?, ?, ?, ?, ?, ?)");
  for (const auto& [name, samples] : timing.timings) {
    const testbed::TimingSummary s = samples.summary();
    row.bind(1, static_cast<std::int64_t>(point_id))
        .bind(2, static_cast<std::int64_t>(repetition))
        .bind(3, name);
    row.bind(4, static_cast<std::int64_t>(s.count));
    if (s.count == 0) {
      row.bind_null(5).bind_null(6).bind_null(7);
    } else {
      row.bind(5, static_cast<double>(s.p50_ns) * 1e-3)
          .bind(6, static_cast<double>(s.p99_ns) * 1e-3);
      row.bind(7, static_cast<double>(s.max_ns) * 1e-3);
    }
    row.run();
  }
  store::SqliteStatement count =
      db.prepare("INSERT OR REPLACE INTO testbed_counters VALUES (?, ?, ?, ?)");
  for (const auto& [name, value] : timing.counters) {
    count.bind(1, static_cast<std::int64_t>(point_id))
        .bind(2, static_cast<std::int64_t>(repetition))
        .bind(3, name);
    count.bind(4, static_cast<std::int64_t>(value));
    count.run();
  }
  transaction.commit();
}

}  // namespace ncsmac::cli
