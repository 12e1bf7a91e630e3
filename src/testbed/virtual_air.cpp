#include "ncsmac/testbed/virtual_air.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <variant>

#include "ncsmac/core/random_stream.hpp"

namespace ncsmac::testbed {
namespace {

// The simulator's stream of node i's received power: (seed, medium, 2'000'000 + i, repetition).
constexpr std::uint64_t kPowerStreamOffset = 2'000'000;

}  // namespace

const char* name(AirOutcome outcome) {
  switch (outcome) {
    case AirOutcome::delivered:
      return "delivered";
    case AirOutcome::partly_delivered:
      return "partly_delivered";
    case AirOutcome::collided:
      return "collided";
    case AirOutcome::link_loss:
      return "link_loss";
    case AirOutcome::half_duplex:
      return "half_duplex";
  }
  return "unknown";
}

VirtualAir::VirtualAir(const TestbedSetup& setup)
    : radio_count_(setup.loop_count() + 1),
      medium_(setup.medium, setup.loop_count() + 1, setup.seed, setup.repetition),
      loops_(setup.loop_count()),
      busy_until_(setup.loop_count() + 1, 0) {
  // As the simulator sets the links: the spread of received powers, then each loop's uplink.
  if (setup.rx_power_spread_db > 0.0) {
    for (std::size_t i = 1; i < radio_count_; ++i) {
      RandomStream power(setup.seed, StreamPurpose::medium, kPowerStreamOffset + i,
                         setup.repetition);
      medium::LinkModel link = setup.medium.default_link;
      link.rx_power_dbm += (power.uniform01() - 0.5) * setup.rx_power_spread_db;
      medium_.set_link(static_cast<medium::RadioId>(i), 0, link);
    }
  }
  for (std::size_t i = 1; i < radio_count_; ++i) {
    if (setup.loops[i - 1].uplink)
      medium_.set_link(static_cast<medium::RadioId>(i), 0, *setup.loops[i - 1].uplink);
  }
}

void VirtualAir::begin(TimeNs now, std::uint16_t sender, DurationNs airtime, DurationNs added_delay,
                       const mac::Frame& frame) {
  if (sender >= radio_count_)
    throw std::out_of_range("virtual air: no radio " + std::to_string(sender));
  // The medium takes starts in order and one frame per radio at a time; datagrams from two
  // processes may arrive a few µs out of that order.
  TimeNs start = std::max({now, latest_start_, busy_until_[sender]});
  if (start != now) ++clamped_;
  const medium::TransmissionId id = medium_.begin_with_airtime(start, sender, airtime);
  latest_start_ = start;
  busy_until_[sender] = medium_.end_time(id);
  ++transmissions_;
  if (const auto* beacon = std::get_if<mac::Beacon>(&frame.payload);
      beacon != nullptr && sender == 0) {
    grid_origin_ = medium_.end_time(id);
    slot_ns_ = static_cast<DurationNs>(beacon->slot_duration_us) * kMicrosecond;
  } else if (std::holds_alternative<mac::Data>(frame.payload) && sender != 0) {
    ++loops_[sender - 1].transmissions;
    if (grid_origin_ && slot_ns_ > 0) {
      const double offset = static_cast<double>(start - added_delay - *grid_origin_);
      const double slots = std::round(offset / static_cast<double>(slot_ns_));
      slot_errors_.add(
          static_cast<std::int64_t>(std::fabs(offset - slots * static_cast<double>(slot_ns_))));
    }
  }
  on_air_.push_back(OnAir{id, start, medium_.end_time(id), airtime, sender, frame});
}

void VirtualAir::hear(TimeNs now, TimeNs start, std::uint16_t sender, DurationNs airtime,
                      DurationNs added_delay, const mac::Frame& frame) {
  if (sender >= radio_count_)
    throw std::out_of_range("virtual air: no radio " + std::to_string(sender));
  const DurationNs late = std::max<DurationNs>(now - start, 0);
  start_lateness_.add(late);
  if (late > 0) ++late_starts_;
  const TimeNs begins = start + late;
  const auto after = std::upper_bound(heard_.begin(), heard_.end(), begins,
                                      [](TimeNs t, const Heard& h) { return t < h.start; });
  heard_.insert(after, Heard{begins, sender, airtime, added_delay, frame});
}

std::optional<TimeNs> VirtualAir::next_event() const {
  std::optional<TimeNs> next = next_end();
  if (!heard_.empty() && (!next || heard_.front().start < *next)) next = heard_.front().start;
  return next;
}

void VirtualAir::advance(TimeNs now, std::vector<AirDelivery>& out,
                         std::vector<AirFrameRecord>* records) {
  for (;;) {
    const std::optional<TimeNs> end = next_end();
    if (!heard_.empty() && heard_.front().start <= now && (!end || heard_.front().start < *end)) {
      const Heard next = std::move(heard_.front());
      heard_.pop_front();
      begin(next.start, next.sender, next.airtime, next.added_delay, next.frame);
    } else if (end && *end <= now) {
      finish(*end, out, records);
    } else {
      return;
    }
  }
}

std::optional<TimeNs> VirtualAir::next_end() const {
  if (on_air_.empty()) return std::nullopt;
  return std::min_element(on_air_.begin(), on_air_.end(),
                          [](const OnAir& a, const OnAir& b) { return a.end < b.end; })
      ->end;
}

void VirtualAir::finish(TimeNs now, std::vector<AirDelivery>& out,
                        std::vector<AirFrameRecord>* records) {
  for (;;) {
    auto ended = std::min_element(on_air_.begin(), on_air_.end(),
                                  [](const OnAir& a, const OnAir& b) { return a.end < b.end; });
    if (ended == on_air_.end() || ended->end > now) break;
    const OnAir frame = std::move(*ended);
    on_air_.erase(ended);
    const mac::NodeAddress destination = frame.frame.header.destination;
    receivers_.clear();
    std::size_t intended = 0;
    std::optional<medium::Reception> first_miss;
    const auto hear = [&](std::uint16_t receiver) {
      ++intended;
      const medium::Reception reception = medium_.outcome(frame.id, receiver);
      if (reception == medium::Reception::received) {
        receivers_.push_back(receiver);
        out.push_back({receiver, frame.airtime, frame.end, frame.frame});
      } else if (!first_miss) {
        first_miss = reception;
      }
      return reception;
    };
    if (destination == mac::broadcast_address) {
      for (std::size_t r = 0; r < radio_count_; ++r) {
        if (r != frame.sender) hear(static_cast<std::uint16_t>(r));
      }
    } else if (destination < radio_count_ && destination != frame.sender) {
      // The testbed runs 1..mac::wire_max_loop_id loops: a radio id fits 16 bits.
      const medium::Reception reception = hear(static_cast<std::uint16_t>(destination));
      if (destination == 0 && std::holds_alternative<mac::Data>(frame.frame.payload)) {
        AirLoopCounters& counters = loops_[frame.sender - 1];
        switch (reception) {
          case medium::Reception::received:
            ++counters.deliveries;
            break;
          case medium::Reception::collision:
            ++counters.collisions;
            break;
          case medium::Reception::link_loss:
            ++counters.link_losses;
            break;
          case medium::Reception::half_duplex:
            ++counters.half_duplex_losses;
            break;
        }
      }
    }
    // A frame to an address no radio has (none intended) reached nobody: a link loss.
    AirOutcome outcome = AirOutcome::link_loss;
    if (intended > 0 && receivers_.size() == intended) {
      outcome = AirOutcome::delivered;
    } else if (!receivers_.empty()) {
      outcome = AirOutcome::partly_delivered;
    } else if (first_miss == medium::Reception::collision) {
      outcome = AirOutcome::collided;
    } else if (first_miss == medium::Reception::half_duplex) {
      outcome = AirOutcome::half_duplex;
    }
    ++outcomes_[static_cast<std::size_t>(frame.frame.type()) - 1]
               [static_cast<std::size_t>(outcome) - 1];
    if (records != nullptr) {
      records->push_back(
          AirFrameRecord{frame.start, frame.airtime, frame.sender, outcome, receivers_, frame.frame});
    }
    if (++frames_since_forget_ >= 1024 && on_air_.empty()) {
      frames_since_forget_ = 0;
      medium_.forget_before(frame.end);
    }
  }
}

}  // namespace ncsmac::testbed
