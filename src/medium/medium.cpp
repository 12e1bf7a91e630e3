#include "ncsmac/medium/medium.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace ncsmac::medium {

namespace {

// Domains of the counter-based draws of one link: no two purposes share numbers.
constexpr std::uint64_t kFrameLossDomain = 0x6c6f73732d66726dULL;     // per transmission id
constexpr std::uint64_t kSojournDomain = 0x67652d736f6a6f75ULL;       // per GE sojourn number
constexpr std::uint64_t kInitialStateDomain = 0x67652d696e697469ULL;  // GE state at time 0
constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;

// The counter-th output of a SplitMix64 sequence whose state starts at mix64(key ^ domain):
// a stateless random function of (key, domain, counter).
std::uint64_t counter_bits(std::uint64_t key, std::uint64_t domain, std::uint64_t counter) {
  return mix64(mix64(key ^ domain) + counter * kGolden);
}

// Uniform on [0, 1) with 53 bits, like RandomStream::uniform01().
double unit(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

// Gilbert–Elliott sojourns are at most 2^61 ns (73 years), so that walking the path up to any
// time below 2^62 ns never overflows.
constexpr double kMaxSojournNs = 0x1.0p61;

bool valid_probability(double p) { return p >= 0.0 && p <= 1.0; }  // false for NaN

void check_link(const LinkModel& link, const char* what) {
  const std::string where(what);
  if (!std::isfinite(link.rx_power_dbm)) {
    throw std::invalid_argument(where + ": rx_power_dbm must be finite");
  }
  if (!valid_probability(link.loss_probability)) {
    throw std::invalid_argument(where + ": loss_probability must be in [0, 1]");
  }
  if (link.gilbert_elliott) {
    const GilbertElliott& ge = *link.gilbert_elliott;
    if (!(ge.mean_good_s > 0.0) || !std::isfinite(ge.mean_good_s) || !(ge.mean_bad_s > 0.0) ||
        !std::isfinite(ge.mean_bad_s)) {
      throw std::invalid_argument(where + ": Gilbert–Elliott mean sojourn times must be > 0 s");
    }
    if (!valid_probability(ge.loss_good) || !valid_probability(ge.loss_bad)) {
      throw std::invalid_argument(where + ": Gilbert–Elliott losses must be in [0, 1]");
    }
  }
}

void check_config(const MediumConfig& c) {
  if (!(c.bit_rate_bps > 0.0) || !std::isfinite(c.bit_rate_bps)) {
    throw std::invalid_argument("MediumConfig: bit_rate_bps must be > 0");
  }
  if (c.preamble_ns < 0) throw std::invalid_argument("MediumConfig: preamble_ns must be ≥ 0");
  if (c.turnaround_ns < 0) {
    throw std::invalid_argument("MediumConfig: turnaround_ns must be ≥ 0");
  }
  if (!std::isfinite(c.capture_threshold_db)) {
    throw std::invalid_argument("MediumConfig: capture_threshold_db must be finite");
  }
  if (c.capture_window_ns && *c.capture_window_ns < 0) {
    throw std::invalid_argument("MediumConfig: capture_window_ns must be ≥ 0");
  }
  if (c.fixed_airtime_ns && *c.fixed_airtime_ns <= 0) {
    throw std::invalid_argument("MediumConfig: fixed_airtime_ns must be > 0");
  }
  check_link(c.default_link, "MediumConfig::default_link");
}

// Power margins are differences of dBm values given in decimal; a margin that is meant to be
// exactly the threshold (e.g. -53.7 vs -59.7 dBm) may come out a few ulps short.
constexpr double kCaptureToleranceDb = 1e-9;

}  // namespace

Medium::Medium(MediumConfig config, std::size_t radio_count, std::uint64_t seed,
               std::uint64_t repetition)
    : config_(std::move(config)), radio_count_(radio_count), seed_(seed), repetition_(repetition) {
  check_config(config_);
  if (radio_count_ < 1 || radio_count_ > std::numeric_limits<RadioId>::max()) {
    throw std::invalid_argument("Medium: radio_count must be in 1..4294967295");
  }
  last_start_.assign(radio_count_, kNever);
  last_end_.assign(radio_count_, kNever);
  links_to_zero_.assign(radio_count_, config_.default_link);
  links_from_zero_.assign(radio_count_, config_.default_link);
  keys_to_zero_.resize(radio_count_);
  keys_from_zero_.resize(radio_count_);
}

std::uint64_t Medium::link_index(RadioId sender, RadioId receiver) const {
  return std::uint64_t{sender} * radio_count_ + receiver;
}

std::uint64_t Medium::link_key(std::uint64_t index) const {
  return RandomStream(seed_, StreamPurpose::medium, index, repetition_).bits();
}

void Medium::set_link(RadioId sender, RadioId receiver, const LinkModel& model) {
  if (sender >= radio_count_ || receiver >= radio_count_) {
    throw std::out_of_range("Medium::set_link: radio id ≥ radio_count");
  }
  if (latest_start_ != kNever) {
    throw std::logic_error("Medium::set_link: links are fixed once a frame has begun");
  }
  check_link(model, "Medium::set_link");
  if (receiver == 0) {
    links_to_zero_[sender] = model;
  } else if (sender == 0) {
    links_from_zero_[receiver] = model;
  } else {
    other_links_.insert_or_assign(link_index(sender, receiver), model);
  }
}

const LinkModel& Medium::link(RadioId sender, RadioId receiver) const {
  if (sender >= radio_count_ || receiver >= radio_count_) {
    throw std::out_of_range("Medium::link: radio id ≥ radio_count");
  }
  return link_of(sender, receiver);
}

const LinkModel& Medium::other_link(RadioId sender, RadioId receiver) const {
  if (other_links_.empty()) return config_.default_link;
  const auto it = other_links_.find(link_index(sender, receiver));
  return it == other_links_.end() ? config_.default_link : it->second;
}

std::uint64_t Medium::cached_link_key(RadioId sender, RadioId receiver) {
  std::optional<std::uint64_t>* key = nullptr;
  if (receiver == 0) {
    key = &keys_to_zero_[sender];
  } else if (sender == 0) {
    key = &keys_from_zero_[receiver];
  } else {
    return link_key(link_index(sender, receiver));
  }
  if (!*key) *key = link_key(link_index(sender, receiver));
  return **key;
}

DurationNs Medium::airtime(std::size_t frame_bytes) const {
  if (config_.fixed_airtime_ns) return *config_.fixed_airtime_ns;
  // 8·bytes·1e9 is exact in a double below 2^53 (frames up to about 1.1 MB), so the division
  // is correctly rounded and the ceiling is exact whenever the quotient is an integer.
  const double payload_ns =
      std::ceil(static_cast<double>(frame_bytes) * 8.0 * 1e9 / config_.bit_rate_bps);
  if (!(payload_ns < 0x1.0p62)) throw std::invalid_argument("Medium::airtime: frame too long");
  return config_.preamble_ns + static_cast<DurationNs>(payload_ns);
}

TransmissionId Medium::begin(TimeNs start, RadioId sender, std::size_t frame_bytes) {
  return begin_with_airtime(start, sender, airtime(frame_bytes));
}

void Medium::throw_bad_begin(TimeNs start, RadioId sender, DurationNs duration) const {
  if (sender >= radio_count_) throw std::out_of_range("Medium::begin: sender ≥ radio_count");
  if (start < latest_start_) {
    throw std::logic_error("Medium::begin: starts must be non-decreasing (" +
                           std::to_string(start) + " ns after " +
                           std::to_string(latest_start_) + " ns)");
  }
  if (start < asked_until_) {
    throw std::logic_error("Medium::begin: start " + std::to_string(start) +
                           " ns is before the end of a frame whose outcome was asked (" +
                           std::to_string(asked_until_) + " ns)");
  }
  if (start < forgotten_until_) {
    throw std::logic_error("Medium::begin: start " + std::to_string(start) +
                           " ns is before the last forget_before() time");
  }
  if (last_end_[sender] != kNever && start < last_end_[sender]) {
    throw std::logic_error("Medium::begin: radio " + std::to_string(sender) +
                           " is still transmitting until " + std::to_string(last_end_[sender]) +
                           " ns");
  }
  if (duration <= 0) throw std::invalid_argument("Medium::begin: a frame needs a positive airtime");
  throw std::logic_error("Medium::begin: invalid call");
}

TransmissionId Medium::begin_with_airtime(TimeNs start, RadioId sender, DurationNs duration) {
  // One test for every rule (the messages are built out of line, in the same order).
  if (sender >= radio_count_ || start < latest_start_ || start < asked_until_ ||
      start < forgotten_until_ || (last_end_[sender] != kNever && start < last_end_[sender]) ||
      duration <= 0) {
    throw_bad_begin(start, sender, duration);
  }
  const TimeNs end = start + duration;
  transmissions_.push_back(Transmission{start, end, sender});
  last_start_[sender] = start;
  last_end_[sender] = end;
  latest_start_ = start;
  max_airtime_ = std::max(max_airtime_, duration);
  return first_id_ + transmissions_.size() - 1;
}

void Medium::throw_unknown(TransmissionId id) const {
  throw std::out_of_range("Medium: transmission " + std::to_string(id) +
                          " is unknown or was forgotten");
}

bool Medium::gilbert_elliott_bad(std::uint64_t index, const GilbertElliott& model, TimeNs time) {
  const double pi_bad = model.mean_bad_s / (model.mean_good_s + model.mean_bad_s);
  auto [it, inserted] = paths_.try_emplace(index);
  GilbertElliottPath& path = it->second;
  const auto is_bad = [&path](std::uint64_t sojourn) {
    return path.first_bad != ((sojourn & 1U) != 0U);
  };
  // Exponential holding time of sojourn j, mean by its state, in whole ns (at least 1).
  const auto duration = [&](std::uint64_t sojourn) {
    const double mean_ns = (is_bad(sojourn) ? model.mean_bad_s : model.mean_good_s) * 1e9;
    const double u = unit(counter_bits(path.key, kSojournDomain, sojourn));
    const double ns = std::ceil(-mean_ns * std::log1p(-u));
    return static_cast<DurationNs>(std::clamp(ns, 1.0, kMaxSojournNs));
  };
  if (inserted) {
    path.key = link_key(index);
    path.first_bad = unit(counter_bits(path.key, kInitialStateDomain, 0)) < pi_bad;
    path.sojourn = 0;
    path.from = 0;
    path.to = duration(0);
  }
  const TimeNs t = std::max<TimeNs>(time, 0);  // the chain starts at time 0
  while (t >= path.to) {
    ++path.sojourn;
    path.from = path.to;
    path.to = path.from + duration(path.sojourn);
  }
  while (t < path.from) {
    --path.sojourn;
    path.to = path.from;
    path.from = path.to - duration(path.sojourn);
  }
  return is_bad(path.sojourn);
}

inline Reception Medium::link_outcome(const IsolatedFrame& frame, RadioId receiver, const LinkModel& own) {
  double loss = own.loss_probability;
  if (own.gilbert_elliott) {
    const GilbertElliott& ge = *own.gilbert_elliott;
    loss = gilbert_elliott_bad(link_index(frame.sender, receiver), ge, frame.start) ? ge.loss_bad
                                                                                     : ge.loss_good;
  }
  if (loss <= 0.0) return Reception::received;
  const double u =
      unit(counter_bits(cached_link_key(frame.sender, receiver), kFrameLossDomain, frame.id));
  return u < loss ? Reception::link_loss : Reception::received;
}

Reception Medium::outcome(TransmissionId id, RadioId receiver) {
  if (receiver >= radio_count_) {
    throw std::out_of_range("Medium::outcome: receiver ≥ radio_count");
  }
  const Transmission& frame = at(id);
  asked_until_ = std::max(asked_until_, frame.end);
  if (receiver == frame.sender) return Reception::half_duplex;

  const LinkModel& own = link_of(frame.sender, receiver);
  bool overlapped = false;
  bool captures = config_.capture_enabled;
  const DurationNs window = capture_window();
  // An overlapping frame g (other than the receiver's own) interferes at the receiver.
  const auto interfere = [&](const Transmission& other) {
    overlapped = true;
    if (!captures) return;
    const double margin = own.rx_power_dbm - link_of(other.sender, receiver).rx_power_dbm;
    if (margin < config_.capture_threshold_db - kCaptureToleranceDb ||
        frame.start > other.start + window) {
      captures = false;
    }
  };

  // Without a transmission of the receiver that reaches into the frame (its last one ends,
  // plus turnaround, by the frame's start, and so do its earlier ones), the outcome is decided
  // as soon as an interferer defeats capture: a collision.
  const bool receiver_quiet =
      last_end_[receiver] == kNever || last_end_[receiver] + config_.turnaround_ns <= frame.start;
  const auto index = static_cast<std::size_t>(id - first_id_);
  // Earlier frames (in start order) matter while they can still reach into the frame: a frame
  // starting at s ends by s + max_airtime_, and the receiver's own one matters until its end
  // plus the turnaround.
  const TimeNs reach = max_airtime_ + config_.turnaround_ns;
  for (std::size_t j = index; j-- > 0;) {
    const Transmission& other = transmissions_[j];
    if (other.start + reach <= frame.start) break;
    if (other.sender == receiver) {
      if (other.end + config_.turnaround_ns > frame.start) return Reception::half_duplex;
    } else if (other.end > frame.start) {
      interfere(other);
      if (receiver_quiet && !captures) return Reception::collision;
    }
  }
  // Later frames matter while they start before the frame ends; all of them overlap it.
  for (std::size_t j = index + 1; j < transmissions_.size(); ++j) {
    const Transmission& other = transmissions_[j];
    if (other.start >= frame.end) break;
    if (other.sender == receiver) return Reception::half_duplex;
    interfere(other);
    if (receiver_quiet && !captures) return Reception::collision;
  }
  if (overlapped && !captures) return Reception::collision;
  return link_outcome(IsolatedFrame{id, frame.start, frame.sender}, receiver, own);
}

std::optional<IsolatedFrame> Medium::isolated(TransmissionId id) {
  const Transmission& frame = at(id);
  const auto index = static_cast<std::size_t>(id - first_id_);
  // outcome() looks at the earlier frames that start within this reach before the frame and
  // at the later ones that start before its end; the nearest of each is the first it meets.
  const TimeNs reach = max_airtime_ + config_.turnaround_ns;
  if (index > 0 && transmissions_[index - 1].start + reach > frame.start) return std::nullopt;
  if (index + 1 < transmissions_.size() && transmissions_[index + 1].start < frame.end) {
    return std::nullopt;
  }
  asked_until_ = std::max(asked_until_, frame.end);
  return IsolatedFrame{id, frame.start, frame.sender};
}

Reception Medium::isolated_outcome(const IsolatedFrame& frame, RadioId receiver) {
  if (receiver >= radio_count_) {
    throw std::out_of_range("Medium::isolated_outcome: receiver ≥ radio_count");
  }
  if (receiver == frame.sender) return Reception::half_duplex;
  return link_outcome(frame, receiver, link_of(frame.sender, receiver));
}

bool Medium::lossless(RadioId sender, RadioId receiver) const {
  const LinkModel& link = this->link(sender, receiver);
  return !link.gilbert_elliott && link.loss_probability <= 0.0;
}

bool Medium::transmitting(RadioId radio, TimeNs time) const {
  if (radio >= radio_count_) throw std::out_of_range("Medium::transmitting: radio ≥ radio_count");
  if (last_start_[radio] == kNever || time >= last_end_[radio]) return false;
  if (time >= last_start_[radio]) return true;
  // An earlier transmission of the radio: one that started at or before `time`, at most one
  // max airtime before it.
  auto it = std::upper_bound(transmissions_.begin(), transmissions_.end(), time,
                             [](TimeNs t, const Transmission& tx) { return t < tx.start; });
  while (it != transmissions_.begin()) {
    --it;
    if (it->start + max_airtime_ <= time) break;
    if (it->sender == radio && it->end > time) return true;
  }
  return false;
}

std::optional<TimeNs> Medium::busy_until(RadioId radio) const {
  if (radio >= radio_count_) throw std::out_of_range("Medium::busy_until: radio ≥ radio_count");
  if (last_end_[radio] == kNever) return std::nullopt;
  return last_end_[radio];
}

void Medium::forget_before(TimeNs time) {
  forgotten_until_ = std::max(forgotten_until_, time);
  // The earliest start of a frame that may still be asked about: a kept frame that ends at or
  // after `time` (the first such in start order starts first), or a frame still to begin.
  TimeNs earliest = std::max({latest_start_, asked_until_, forgotten_until_});
  for (const Transmission& tx : transmissions_) {
    if (tx.end >= time) {
      earliest = std::min(earliest, tx.start);
      break;
    }
  }
  // A frame matters to a frame f only if it ends, plus turnaround_ns, after f starts (it
  // overlaps f, or its sender is still turning around when f starts). Drop the longest prefix
  // of frames that matter to none of those: under a load whose frames overlap in endless
  // chains, what is kept stays the frames near `time`.
  std::size_t drop = 0;
  while (drop < transmissions_.size() &&
         transmissions_[drop].end + config_.turnaround_ns <= earliest) {
    ++drop;
  }
  transmissions_.erase(transmissions_.begin(),
                       transmissions_.begin() + static_cast<std::ptrdiff_t>(drop));
  first_id_ += drop;
}

}  // namespace ncsmac::medium
