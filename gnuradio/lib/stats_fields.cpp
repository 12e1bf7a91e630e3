#include "stats_fields.hpp"

#include <fmt/format.h>

namespace ncsmac::radio {

std::vector<StatsField> stats_fields(const mac::MacStats& mac, const RadioCounters& counters,
                                     const testbed::TimingSummary& timer_lateness) {
  std::vector<StatsField> f = {
      {"mac_updates_received", mac.updates_received},
      {"mac_updates_dropped", mac.updates_dropped},
      {"mac_data_frames_sent", mac.data_frames_sent},
      {"mac_beacons_sent", mac.beacons_sent},
      {"mac_polls_sent", mac.polls_sent},
      {"mac_acks_sent", mac.acks_sent},
      {"mac_poll_timeouts", mac.poll_timeouts},
      {"mac_poll_round_trips", mac.poll_round_trips},
      {"mac_mean_poll_round_trip_us", mac.mean_poll_round_trip_ns() / 1e3},
      {"mac_poll_round_trip_max_us", static_cast<double>(mac.poll_round_trip_max_ns) / 1e3},
      {"mac_late_poll_answers", mac.late_poll_answers},
      {"mac_frames_received", mac.frames_received},
      {"mac_frames_ignored", mac.frames_ignored},
      {"mac_frames_rejected", mac.frames_rejected},
      {"mac_acks_received", mac.acks_received},
      {"app_received", counters.app_received},
      {"app_rejected", counters.app_rejected},
      {"app_sent", counters.app_sent},
      {"phy_received", counters.phy_received},
      {"phy_rejected", counters.phy_rejected},
      {"phy_sent", counters.phy_sent},
      {"inputs_before_start", counters.inputs_before_start},
      {"not_pdus", counters.not_pdus},
  };
  for (std::size_t code = 0; code < kDecodeErrorCodes; ++code) {
    f.push_back({fmt::format("phy_rejected_{}", mac::name(static_cast<mac::DecodeErrorCode>(code))),
                 counters.phy_rejected_by_reason[code]});
  }
  f.push_back({"timer_lateness_count", static_cast<std::uint64_t>(timer_lateness.count)});
  f.push_back({"timer_lateness_p50_us", static_cast<double>(timer_lateness.p50_ns) / 1e3});
  f.push_back({"timer_lateness_p99_us", static_cast<double>(timer_lateness.p99_ns) / 1e3});
  f.push_back({"timer_lateness_max_us", static_cast<double>(timer_lateness.max_ns) / 1e3});
  return f;
}

std::string stats_line(const std::vector<StatsField>& fields) {
  std::string out;
  for (const StatsField& field : fields) {
    if (!out.empty()) out += ' ';
    out += field.name;
    out += '=';
    std::visit([&out](auto v) { out += fmt::format("{}", v); }, field.value);
  }
  return out;
}

}  // namespace ncsmac::radio
