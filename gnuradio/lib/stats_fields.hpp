// The numbers a MAC block reports on its `stats` port and in its log: the machine's MacStats,
// the block's RadioCounters and the timer lateness (real time, how late each wakeup of the
// machine ran after its wanted time), as named fields. One list, so the port's dictionary, the
// log line and the Python accessor cannot disagree.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "ncsmac/mac/mac_stats.hpp"
#include "ncsmac/testbed/timing_samples.hpp"
#include "radio_counters.hpp"

namespace ncsmac::radio {

struct StatsField {
  std::string name;
  std::variant<std::uint64_t, std::int64_t, double> value;
};

// mac_* for the machine's counters, ports' counters by their names (phy_rejected_bad_crc ...),
// timer_lateness_{count,p50_us,p99_us,max_us}.
std::vector<StatsField> stats_fields(const mac::MacStats& mac, const RadioCounters& counters,
                                     const testbed::TimingSummary& timer_lateness);

// "name=value name=value ..." for the log.
std::string stats_line(const std::vector<StatsField>& fields);

}  // namespace ncsmac::radio
