#include "ncsmac/sim/simulator.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <deque>
#include <fmt/format.h>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "ncsmac/control/control_loop.hpp"
#include "ncsmac/control/scalar_loop_batch.hpp"
#include "ncsmac/mac/wire_format.hpp"
#include "ncsmac/sim/batched_ideal_engine.hpp"
#include "ncsmac/sim/event_queue.hpp"
#include "ncsmac/sim/mac_pass_engine.hpp"
#include "ncsmac/sim/loop_timing.hpp"

namespace ncsmac::sim {
namespace {

using mac::Frame;
using mac::MacActions;
using medium::RadioId;
using medium::TransmissionId;

constexpr std::uint64_t kJitterStreamOffset = 1'000'000;
constexpr TimeNs kNoTimer = std::numeric_limits<TimeNs>::max();

// The frames every radio has queued or on the air, in one pool: a Frame holds a beacon's
// schedule inline (4 KiB), so that a ring of frames per radio cost N times that, while the
// frames queued at one time are few. A frame stays at its element from enqueue until its
// transmission ends, and a std::deque keeps elements in place as it grows: the sender's frame
// stays valid while its receivers queue theirs.
class FramePool {
 public:
  std::uint32_t add(const Frame& frame) {
    if (free_.empty()) {
      frames_.push_back(frame);
      return static_cast<std::uint32_t>(frames_.size() - 1);
    }
    const std::uint32_t index = free_.back();
    free_.pop_back();
    frames_[index] = frame;
    return index;
  }
  void release(std::uint32_t index) { free_.push_back(index); }
  const Frame& operator[](std::uint32_t index) const { return frames_[index]; }

 private:
  std::deque<Frame> frames_;
  std::vector<std::uint32_t> free_;
};

// One radio: the gateway (index 0) or a loop's node (index i). Its frames are the pool's
// elements in `ring`, in order: the one on the air first while `sending` (from its
// transmission_start until its receivers handled it at its transmission_end; a half-duplex
// radio has one frame on the air at most, the medium refuses a second), then the ones waiting
// until the radio is free. The timer's fields come first: every call into a MAC reads them
// (one cache line per radio, not three, for a beacon heard by N nodes).
//
// Timers are re-armed lazily. A MAC that moves its wakeup later while its timer event is
// queued (a polling gateway moves its timeout at every poll) leaves that event in the queue:
// when it fires, the timer is re-queued for the wakeup then wanted, with the sequence number
// reserved when the wakeup was set (EventQueue::reserve_sequence), so the event order is the
// one an event queued at every re-arm gives. An earlier wakeup queues an event at once and
// makes the one queued before stale (`timer_generation`).
struct Radio {
  TimeNs timer_at = kNoTimer;  // the wakeup the MAC wants; kNoTimer for none
  TimeNs queued_at = kNoTimer;  // when its queued timer event fires; kNoTimer for none
  std::uint64_t timer_generation = 0;  // of the queued event
  std::uint64_t timer_sequence = 0;    // reserved for timer_at, when later than queued_at
  bool start_pending = false;
  bool sending = false;  // ring's front is on the air
  // The queued timer's place among events of its instant came from a catch-up (MAC pass,
  // Simulation::catch_up), not from the call that set it in the event engine.
  bool lazy_sequence = false;
  TimeNs free_at = 0;    // end of its last transmission
  std::vector<std::uint32_t> ring;  // FramePool elements; a power of two of them, or none
  std::size_t head = 0;     // the front's element
  std::size_t count = 0;    // frames in the ring, the one on the air included
  RandomStream jitter;

  std::size_t waiting() const { return count - (sending ? 1 : 0); }
  std::uint32_t front() const { return ring[head]; }
  void enqueue(std::uint32_t frame) {
    if (count == ring.size()) grow();
    ring[(head + count) & (ring.size() - 1)] = frame;
    ++count;
  }
  // After the front's transmission_end; returns its element for the pool.
  std::uint32_t release_front() {
    const std::uint32_t frame = ring[head];
    head = (head + 1) & (ring.size() - 1);
    --count;
    sending = false;
    return frame;
  }
  // Doubles the ring, its frames in order from element 0.
  void grow() {
    std::vector<std::uint32_t> grown(std::max<std::size_t>(1, 2 * ring.size()));
    for (std::size_t k = 0; k < count; ++k) grown[k] = ring[(head + k) & (ring.size() - 1)];
    ring = std::move(grown);
    head = 0;
  }
};

// A sample touches the first members. A scalar loop (n = m = 1) is stepped from the
// simulation's ScalarLoopBatch (its index `scalar`), any other by its own ControlLoop: the
// two give the same results bit for bit (control/scalar_loop_batch.hpp).
struct LoopRuntime {
  std::unique_ptr<mac::NodeMac> mac;
  TimeNs phase = 0;
  std::uint32_t next_update_sequence = 0;
  std::uint32_t scalar = 0;               // index in scalar_loops_ when !general
  std::unique_ptr<ControlLoop> general;  // null for a scalar loop
  LoopResult counters;
  std::uint64_t beacon_cursor = 0;  // MAC pass: the deferred beacons it has taken (catch_up)
};

// Loops that sample at one instant: sampling_order_[begin, end), all of one phase.
struct SamplingGroup {
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
};

class Simulation {
 public:
  Simulation(const SimulationConfig& config, std::uint64_t repetition,
             const std::atomic<bool>& stop, DeliveryLog* log);
  RunResult run();

 private:
  // Every loop of a group at its sampling instant, in order; stops early when a state stops
  // being finite (ended_).
  void on_sampling_group(SamplingGroup group, Step step, TimeNs now);
  // One loop's sample, control step and divergence check, then its MAC's handle_update;
  // false when the run ends.
  bool on_sampling_instant(std::size_t loop_index, Step step, TimeNs now);
  void record_trace(const LoopRuntime& loop, mac::LoopId loop_id, Step step,
                    const mac::Data& update);
  // After the last sampling instant of a round (`step`): the next round starts, unless the
  // stop flag is raised. Once per sampling period of simulated time.
  void next_round(Step step);
  // The event loop up to every loop's last sampling instant: rounds of the sampling groups
  // when every loop samples at the network's period, else each group on its own grid.
  void run_rounds();
  void run_own_grids();
  // A MAC pass (DeliveryLog::mac_pass): the queued events up to the last sampling instant, no
  // sampling instant among them. A node gets the samples it has not had (feed_node) before any
  // other call into it and at the end, each at its own instant, so it sees the calls the event
  // engine makes, in their order and at their times. That holds while a sample asks for nothing
  // and leaves the node's wakeup as it was: a polling node's samples always do, a
  // beacon-schedule node's do except while its slot walk is unknown. A sample that does not
  // marks the pass failed (DeliveryLog::mac_pass_failed) and ends it: the event engine then
  // runs the repetition.
  void run_mac_pass();
  // Loop k's samples before `bound` (`including_bound`: at it too), handed to its node after
  // the beacons it is owed (catch_up).
  void feed_node(std::size_t k, TimeNs bound, bool including_bound);
  // Loop k's samples of steps before `end`; `checked`: each must ask for nothing (else the
  // pass fails), unchecked: it only must not transmit (samples before a deferred beacon).
  [[gnu::always_inline]] void feed_samples(std::size_t k, Step end, bool checked);
  // The MAC pass's deferred fan-out. A beacon that isolated on the air (Medium::isolated) and
  // that the nodes promise to take late (NodeMac::unnamed_quiet_until) goes at its end only to
  // the loops its schedule names; it is logged for the others. A node takes the beacons it is
  // owed before its next call, through catch_up: the last it received (their outcomes are
  // decided then, as the medium would have decided them at the end), the earlier ones counted
  // as superseded. Returns false when the beacon goes to every node, each caught up first.
  [[gnu::noinline]] bool defer_beacon(TransmissionId id, const Frame& frame, TimeNs now);
  // Loop k's node takes its deferred beacons before a call at `now`, and its timer is re-armed
  // for the wakeup then wanted. The pass fails (for the event engine) if that wakeup passed
  // before `now` or a replayed call asked for something. Out of line: the callers' common path
  // finds nothing owed.
  [[gnu::noinline]] void catch_up(std::size_t k, TimeNs now);
  // Drops the deferred beacons that every node has taken, when the log has doubled.
  void trim_deferred();
  // The MAC pass cannot follow the event engine here: the event engine runs the repetition.
  [[gnu::cold, gnu::noinline]] void fail_pass();
  // How many samples loop `loop` takes before time `at`: phase + s·T_s < at.
  Step samples_before(const LoopRuntime& loop, TimeNs at) const {
    if (at <= loop.phase) return 0;
    const Step samples = (at - loop.phase + config_.sample_period - 1) / config_.sample_period;
    return std::min(samples, config_.step_count);
  }
  // Whether an event at `time` of `kind` goes before a sampling instant at `sample_time`:
  // when earlier, or at that instant when of an earlier kind (only frames that end: EventKind).
  static bool before_sampling_instant(TimeNs time, EventKind kind, TimeNs sample_time) {
    return time < sample_time || (time == sample_time && kind < EventKind::sampling_instant);
  }
  // The queued event that goes before a sampling instant at `sample_time`, if any, is handled;
  // false when the sampling instant is next.
  bool handle_event_before(TimeNs sample_time);
  [[gnu::cold, noreturn]] void throw_stopped(Step step) const;
  // Loop `loop_id`'s next state has |x|^2 = norm_sq above the divergence threshold or not
  // finite: the first such state flags the run as diverged; the run goes on (its MAC and AoI
  // figures stay meaningful) until a state is not finite, which ends it. Returns false then.
  [[gnu::cold, gnu::noinline]] bool on_large_state(const LoopRuntime& loop, mac::LoopId loop_id, Step step,
                                    double norm_sq);
  // The event handlers stay out of line: inlined into run()'s loop they made every sampling
  // instant pay for their registers (about 3 % more instructions per loop-step).
  [[gnu::noinline]] void on_timer(RadioId radio, std::uint64_t generation, TimeNs now);
  [[gnu::noinline]] void on_transmission_start(RadioId radio, TimeNs now);
  [[gnu::noinline]] void on_transmission_end(RadioId sender, TransmissionId id, TimeNs now);
  // The medium takes radio's `frame` at `now`.
  struct Begun {
    TransmissionId id;
    TimeNs end;
  };
  Begun begin_transmission(RadioId radio, const Frame& frame, TimeNs now);
  // A frame to one receiver ends: its outcome there, counted for a data frame to the gateway,
  // and the frame to the receiver if received.
  void end_unicast(RadioId sender, TransmissionId id, const Frame& frame, TimeNs now);
  // After a transmission's end: the medium forgets what no later question needs.
  void after_transmission_end(TimeNs now);
  // The MAC pass's direct transmission (direct_): its next event, as the queue's would be
  // handled.
  [[gnu::noinline]] void on_direct_event();
  // The direct transmission goes into its radio's ring and its event into the queue, with the
  // sequence number it was given: from then on it is a transmission like the others.
  [[gnu::noinline]] void queue_direct();

  // After every call into a MAC: queues its frames, forwards its updates, re-reads its wakeup.
  // Inline, for the common call that asked for nothing.
  void after_mac_call(RadioId radio, TimeNs now) {
    if (!actions_.empty()) take_actions(radio, now);
    rearm_timer(radio, now);
  }
  void take_actions(RadioId radio, TimeNs now);
  void rearm_timer(RadioId radio, TimeNs now) {
    const TimeNs at = wakeup_at(radio, now);
    if (at == radios_[radio].timer_at) return;
    arm_timer(radio, at);
  }
  [[gnu::always_inline]] void arm_timer(RadioId radio, TimeNs at);
  void schedule_start(RadioId radio, TimeNs now);
  // When radio's next frame can start, asked for at `now`: after the processing delay and its
  // jitter (a draw of the radio's stream) and after its transmission on the air.
  TimeNs start_time(Radio& radio, TimeNs now);
  void deliver_to_controller(const mac::Data& update, TimeNs now);
  DurationNs airtime_of(const Frame& frame) const;
  // The wakeup radio's MAC wants, `now` at the earliest; kNoTimer for none. Each branch takes
  // its call's std::optional apart at once: one optional for both calls went through the stack,
  // and its 16-byte load waited for the two 8-byte stores (no store forwarding), at every call.
  TimeNs wakeup_at(RadioId radio, TimeNs now) const {
    if (radio == 0) {
      const std::optional<TimeNs> wake = gateway_->next_wakeup();
      return wake ? std::max(*wake, now) : kNoTimer;
    }
    const std::optional<TimeNs> wake = nodes_[radio - 1]->next_wakeup();
    return wake ? std::max(*wake, now) : kNoTimer;
  }
  void hand_frame(RadioId receiver, const Frame& frame, TimeNs now);

  // The gateway's error model for a loop: one per distinct (A, Σ, M) among the recent ones,
  // M the design's control-cost weight, so that N loops of a few classes share a few tables
  // (a lookup depends on A, Σ, M and Δ only).
  std::shared_ptr<ErrorModel> shared_error_model(const LoopSetup& setup);

  const SimulationConfig& config_;
  std::uint64_t repetition_;
  double divergence_limit_;  // the config's threshold, at most the largest finite double
  bool ended_ = false;       // a state stopped being finite
  struct SharedErrorModel {
    Matrix A, sigma, weight;
    std::shared_ptr<ErrorModel> model;
  };
  std::vector<SharedErrorModel> error_models_;
  std::vector<LoopRuntime> loops_;
  ScalarLoopBatch scalar_loops_;
  std::vector<mac::NodeMac*> nodes_;  // loops_[i].mac, packed: the event loop's lookups
  std::unique_ptr<mac::GatewayMac> gateway_;
  std::vector<Radio> radios_;
  FramePool frames_;
  medium::Medium medium_;
  EventQueue events_;
  MacActions actions_;  // every MAC call's, carried out and cleared after the call
  RunResult result_;
  mac::Data update_;        // scratch of on_sampling_instant
  Vector delivered_state_;  // scratch of deliver_to_controller
  std::uint64_t events_since_forget_ = 0;
  // airtime_of's last frame size and its airtime (a polling gateway's polls are all one size).
  mutable std::size_t last_frame_bytes_ = 0;
  mutable DurationNs last_airtime_ = 0;
  // The sampling instants, outside the event queue: loop i samples at phase_i + t·T_s, and
  // within one instant loops of equal phase sample in index order (what the queue's insertion
  // order gave them: step 0 is pushed in index order, step t + 1 when step t is handled). So
  // the instants of one round are the loops sorted by (phase, index), cut into groups of one
  // phase, and the next instant is a cursor into the groups instead of N queue entries. A
  // group is stepped in one go: nothing a loop's sample causes can come before the next
  // loop's sample at the same instant (MAC timers and transmission starts it queues are of
  // later kinds, and a transmission that ends is queued only when one starts).
  std::vector<std::uint32_t> sampling_order_;
  std::vector<SamplingGroup> sampling_groups_;
  std::size_t sampling_cursor_ = 0;  // the next group
  Step sampling_round_ = 0;
  // Last, so that the members the event loop touches keep their places.
  const std::atomic<bool>& stop_;
  DeliveryLog* delivery_log_;  // null unless recording for an engine that replays the loops
  // A MAC pass (DeliveryLog::mac_pass): no plant or controller is stepped, an update carries 0.
  bool mac_pass_;
  // The MAC pass's deferred beacons (defer_beacon), beacon g at deferred_[g − deferred_base_],
  // its schedule in deferred_schedules_ (not the frame: a Frame holds room for the longest
  // schedule); loop k has taken those before loops_[k].beacon_cursor, and deferred_end_ is the
  // next beacon's index. Every deferred beacon arrived
  // before the previous one's unnamed_quiet_until, the last one's is deferred_quiet_until_.
  struct DeferredBeacon {
    medium::IsolatedFrame air;
    TimeNs arrival = 0;
    mac::MacHeader header;
    std::uint16_t frame_length_slots = 0;
    std::uint32_t slot_duration_us = 0;
    std::uint64_t slot_index = 0;
    std::size_t schedule_begin = 0;  // in deferred_schedules_
    std::size_t schedule_size = 0;
  };
  std::vector<DeferredBeacon> deferred_;
  std::uint64_t deferred_base_ = 0;
  std::uint64_t deferred_end_ = 0;
  std::size_t deferred_trim_at_ = 64;
  TimeNs deferred_quiet_until_ = 0;
  std::vector<mac::LoopId> deferred_schedules_;
  // Scratch of catch_up, on the heap: a Frame holds room for the longest schedule (4 KiB).
  std::unique_ptr<Frame> replayed_beacon_;
  std::vector<mac::LoopId> named_;  // scratch of defer_beacon
  // The last timer that called a MAC in a MAC pass: two at one instant are in the event
  // engine's order only if neither took its place from a catch-up.
  TimeNs last_fired_at_ = std::numeric_limits<TimeNs>::min();
  bool last_fired_lazy_ = false;
  // The MAC pass's direct transmission: one unicast frame that an idle radio was asked to send
  // (take_actions) is kept out of the radio's ring and the frame pool, and its next event, its
  // start and then its end, out of the queue, with the sequence number a push would have given
  // it (EventQueue::reserve_sequence). run_mac_pass handles it when the queue has nothing
  // before it. A poll and its answer so cost no queue trips. At most one at a time; a radio
  // asked for another frame while its own is direct queues it first (queue_direct).
  struct DirectTransmission {
    bool active = false;
    EventKind kind = EventKind::transmission_start;  // or transmission_end, once started
    RadioId radio = 0;
    TimeNs time = 0;
    std::uint64_t sequence = 0;
    TransmissionId id = 0;  // once started
  };
  DirectTransmission direct_;
  // Its frame, the one element of direct_frames_, and the frame whose end is being handled
  // while a receiver's answer becomes the next direct transmission. Each comes in by swapping
  // vectors with MacActions::transmit, not by a copy: a Frame holds room for the longest
  // schedule, and a copy reads the header wider than the MAC wrote it (no store forwarding).
  std::vector<Frame> direct_frames_;
  std::vector<Frame> ending_frames_;
};

Simulation::Simulation(const SimulationConfig& config, std::uint64_t repetition,
                       const std::atomic<bool>& stop, DeliveryLog* log)
    : config_(config),
      repetition_(repetition),
      divergence_limit_(std::min(config.divergence_threshold, std::numeric_limits<double>::max())),
      medium_(config.medium, config.loops.size() + 1, config.seed, repetition),
      stop_(stop),
      delivery_log_(log),
      mac_pass_(log != nullptr && log->mac_pass) {
  if (config.loops.empty()) throw std::invalid_argument("simulation: no loops");
  if (config.loops.size() > mac::max_loop_id) throw std::invalid_argument("simulation: too many loops");
  if (config.sample_period <= 0) throw std::invalid_argument("simulation: sample period must be > 0");
  for (const mac::LoopId traced : config.traced_loops) {
    if (traced > std::numeric_limits<decltype(TraceRow::loop)>::max()) {
      throw std::invalid_argument(fmt::format(
          "simulation: traced loop {}: a trace row names loops 1..65535", traced));
    }
  }
  if (!config.make_node || !config.make_gateway) {
    throw std::invalid_argument("simulation: node and gateway factories are required");
  }
  const std::size_t n = config.loops.size();
  GatewayContext context;
  context.loop_count = n;
  context.sample_period = config.sample_period;
  // Every per-loop array at its final size at once: one that doubles holds the old and the
  // new elements at its peak (bench/README.md, "N up to 10^5 loops").
  loops_.reserve(n);
  nodes_.reserve(n);
  radios_.reserve(n + 1);
  scalar_loops_.reserve(n);
  context.error_models.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto loop_id = static_cast<mac::LoopId>(i + 1);
    const LoopSetup& setup = config.loops[i];
    // One error model per distinct (A, Σ, M) for the gateway and the controllers alike.
    std::shared_ptr<ErrorModel> error_model = shared_error_model(setup);
    context.error_models.push_back(error_model.get());
    if (mac_pass_) delivery_log_->error_models.push_back(error_model);  // for the replay
    NoiseStream noise(config.seed, loop_id, repetition);
    LoopRuntime runtime{
        config.make_node(loop_id,
                         RandomStream(config.seed, StreamPurpose::mac_node, loop_id, repetition)),
        0, 0, 0, nullptr, LoopResult{}};
    // Its window in its own steps, covering the network window's seconds (loop_timing.hpp).
    const EvaluationWindow window = loop_window(config, i);
    if (setup.system.state_dim() == 1 && setup.system.input_dim() == 1) {
      runtime.scalar = static_cast<std::uint32_t>(scalar_loops_.add(
          setup.system, setup.design, noise, 0.0, window, std::move(error_model)));
    } else {
      runtime.general = std::make_unique<ControlLoop>(
          setup.system, setup.design, noise, Vector::Zero(setup.system.state_dim()), window,
          std::move(error_model));
    }
    runtime.counters.class_name = setup.class_name;
    const DurationNs period = loop_sample_period(config, i);
    if (period <= 0) throw std::invalid_argument("simulation: a loop's sample period must be > 0");
    if (config.phases == PhaseMode::random) {
      RandomStream timing(config.seed, StreamPurpose::timing, loop_id, repetition);
      runtime.phase = static_cast<TimeNs>(timing.below(static_cast<std::uint64_t>(period)));
    }
    if (mac_pass_) delivery_log_->phases.push_back(runtime.phase);
    loops_.push_back(std::move(runtime));
    nodes_.push_back(loops_.back().mac.get());
  }
  gateway_ = config.make_gateway(
      context, RandomStream(config.seed, StreamPurpose::mac_gateway, 0, repetition));
  for (std::size_t r = 0; r <= n; ++r) {
    radios_.push_back(Radio{kNoTimer, kNoTimer, 0, 0, false, false, false, 0, {}, 0, 0,
                            RandomStream(config.seed, StreamPurpose::timing,
                                         kJitterStreamOffset + r, repetition)});
  }
  if (config.rx_power_spread_db > 0.0) {
    for (std::size_t i = 1; i <= n; ++i) {
      RandomStream power(config.seed, StreamPurpose::medium, 2'000'000 + i, repetition);
      medium::LinkModel link = config.medium.default_link;
      link.rx_power_dbm += (power.uniform01() - 0.5) * config.rx_power_spread_db;
      medium_.set_link(static_cast<RadioId>(i), 0, link);
    }
  }
  for (std::size_t i = 1; i <= n; ++i) {
    if (config.loops[i - 1].uplink) medium_.set_link(static_cast<RadioId>(i), 0, *config.loops[i - 1].uplink);
  }
  if (mac_pass_) {
    direct_frames_.reserve(1);
    ending_frames_.reserve(1);
  }
  result_.repetition = repetition;
  result_.loops.resize(n);
}

std::shared_ptr<ErrorModel> Simulation::shared_error_model(const LoopSetup& setup) {
  const Matrix& A = setup.system.A();
  const Matrix& sigma = setup.system.sigma();
  const Matrix& weight = setup.design.control_cost_weight;
  constexpr std::size_t kRecent = 8;  // bounds the search: O(N) setup for N distinct loops
  const std::size_t first = error_models_.size() > kRecent ? error_models_.size() - kRecent : 0;
  for (std::size_t k = error_models_.size(); k-- > first;) {
    const SharedErrorModel& shared = error_models_[k];
    if (same_matrix(shared.A, A) && same_matrix(shared.sigma, sigma) &&
        same_matrix(shared.weight, weight)) {
      return shared.model;
    }
  }
  error_models_.push_back(
      SharedErrorModel{A, sigma, weight, std::make_shared<ErrorModel>(A, sigma, weight)});
  return error_models_.back().model;
}

DurationNs Simulation::airtime_of(const Frame& frame) const {
  const bool is_data = std::holds_alternative<mac::Data>(frame.payload);
  if (is_data && config_.data_airtime) return *config_.data_airtime;
  if (!is_data && config_.control_airtime) return *config_.control_airtime;
  // The MACs' frames are not checked against the wire format here: nothing is encoded.
  const std::size_t bytes = mac::encoded_size_unchecked(frame);
  if (bytes != last_frame_bytes_) {
    last_frame_bytes_ = bytes;  // never 0: every frame has its header
    last_airtime_ = medium_.airtime(bytes);
  }
  return last_airtime_;
}

inline void Simulation::arm_timer(RadioId radio, TimeNs at) {
  Radio& r = radios_[radio];
  r.timer_at = at;
  r.lazy_sequence = false;
  if (at == kNoTimer) return;  // a queued event fires and finds no wakeup
  if (r.queued_at < at) {
    r.timer_sequence = events_.reserve_sequence();  // re-queued when the queued event fires
    return;
  }
  r.queued_at = at;
  ++r.timer_generation;
  events_.push(at, EventKind::mac_timer, radio, r.timer_generation);
}

inline TimeNs Simulation::start_time(Radio& r, TimeNs now) {
  DurationNs delay = config_.processing_delay;
  if (config_.processing_jitter > 0) {
    delay += static_cast<DurationNs>(
        r.jitter.below(static_cast<std::uint64_t>(config_.processing_jitter) + 1));
  }
  return std::max(now + delay, r.free_at);
}

void Simulation::schedule_start(RadioId radio, TimeNs now) {
  Radio& r = radios_[radio];
  if (r.start_pending || r.waiting() == 0) return;
  const TimeNs start = start_time(r, now);
  r.start_pending = true;
  events_.push(start, EventKind::transmission_start, radio);
}

void Simulation::deliver_to_controller(const mac::Data& update, TimeNs now) {
  if (update.loop_id == mac::no_loop || update.loop_id > loops_.size()) return;
  LoopRuntime& loop = loops_[update.loop_id - 1];
  if (!loop.general) {
    if (update.state.size() != 1) return;  // malformed: not this loop's
    if (delivery_log_ != nullptr) {
      // Its samples so far: the step its next sample is.
      delivery_log_->deliveries.push_back(
          {mac_pass_ ? samples_before(loop, now) : static_cast<Step>(loop.next_update_sequence),
           update.loop_id - 1U, update.generation_step});
      if (mac_pass_) return;  // no controller to inform
    }
    scalar_loops_.offer_update(loop.scalar, update.generation_step, update.state[0]);
    return;
  }
  const Eigen::Index n = loop.general->sample().size();
  if (static_cast<Eigen::Index>(update.state.size()) != n) return;  // malformed: not this loop's
  delivered_state_.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    delivered_state_(k) = update.state[static_cast<std::size_t>(k)];
  }
  loop.general->offer_update(update.generation_step, delivered_state_);
}

// Without actions schedule_start would change nothing (after_mac_call skips this): a radio
// with queued frames always has its start pending (set when frames are queued, renewed when
// one of several starts).
void Simulation::take_actions(RadioId radio, TimeNs now) {
  if (direct_.active && direct_.radio == radio) queue_direct();
  Radio& r = radios_[radio];
  const bool direct = mac_pass_ && !direct_.active && actions_.transmit.size() == 1 && r.count == 0 &&
                      !r.start_pending &&
                      actions_.transmit.front().header.destination != mac::broadcast_address;
  if (direct) {
    std::swap(actions_.transmit, direct_frames_);  // the MACs get an earlier frame's vector
  } else {
    for (const Frame& frame : actions_.transmit) r.enqueue(frames_.add(frame));
  }
  for (const mac::Data& update : actions_.deliver) deliver_to_controller(update, now);
  actions_.clear();
  if (!direct) {
    schedule_start(radio, now);
    return;
  }
  // Where schedule_start would have queued its start.
  const TimeNs start = start_time(r, now);
  direct_ = DirectTransmission{true, EventKind::transmission_start, radio, start,
                               events_.reserve_sequence(), 0};
}

void Simulation::queue_direct() {
  Radio& r = radios_[direct_.radio];
  r.enqueue(frames_.add(direct_frames_.front()));
  if (direct_.kind == EventKind::transmission_start) {
    r.start_pending = true;
  } else {
    r.sending = true;
  }
  events_.push_reserved(direct_.time, direct_.kind, direct_.radio, direct_.id, direct_.sequence);
  direct_.active = false;
}

void Simulation::on_direct_event() {
  const RadioId radio = direct_.radio;
  const TimeNs now = direct_.time;
  if (direct_.kind == EventKind::transmission_start) {
    const Begun begun = begin_transmission(radio, direct_frames_.front(), now);
    direct_.kind = EventKind::transmission_end;
    direct_.time = begun.end;
    direct_.id = begun.id;
    direct_.sequence = events_.reserve_sequence();  // where its end would have been queued
    return;
  }
  direct_.active = false;
  // The receiver's answer may become the next direct transmission, in the other frame.
  std::swap(direct_frames_, ending_frames_);
  end_unicast(radio, direct_.id, ending_frames_.front(), now);
  after_transmission_end(now);
}

void Simulation::hand_frame(RadioId receiver, const Frame& frame, TimeNs now) {
  if (receiver == 0) {
    gateway_->handle_frame(now, frame, actions_);
  } else {
    // A frame ends before the samples of its instant (EventKind).
    if (mac_pass_) feed_node(receiver - 1, now, false);
    nodes_[receiver - 1]->handle_frame(now, frame, actions_);
  }
  after_mac_call(receiver, now);
}

void Simulation::on_sampling_group(SamplingGroup group, Step step, TimeNs now) {
  for (std::uint32_t i = group.begin; i < group.end; ++i) {
    if (!on_sampling_instant(sampling_order_[i], step, now)) return;
  }
}

bool Simulation::on_sampling_instant(std::size_t loop_index, Step step, TimeNs now) {
  LoopRuntime& loop = loops_[loop_index];
  const auto loop_id = static_cast<mac::LoopId>(loop_index + 1);
  mac::Data& update = update_;
  update.loop_id = loop_id;
  update.update_sequence = loop.next_update_sequence++;
  update.generation_step = step;
  double norm_sq = 0;
  if (!loop.general) {
    const double x = scalar_loops_.sample(loop.scalar);
    if (update.state.size() == 1) {
      update.state[0] = x;  // no memmove call
    } else {
      update.state.assign(&x, &x + 1);
    }
    scalar_loops_.control(loop.scalar);
    if (!config_.traced_loops.empty()) record_trace(loop, loop_id, step, update);
    const double x_next = scalar_loops_.sample(loop.scalar);
    norm_sq = x_next * x_next;  // squaredNorm of one entry (Eigen's reduction starts from it)
  } else {
    ControlLoop& control = *loop.general;
    const Vector& x = control.sample();
    update.state.assign(x.data(), x.data() + x.size());
    control.control();
    if (!config_.traced_loops.empty()) record_trace(loop, loop_id, step, update);
    const Vector& x_next = control.sample();
    norm_sq = x_next.size() == 1 ? x_next(0) * x_next(0) : x_next.squaredNorm();
  }
  // One comparison: NaN and +inf fail it too (divergence_limit_ is at most the largest double).
  if (!(norm_sq <= divergence_limit_) && !on_large_state(loop, loop_id, step, norm_sq)) return false;
  // false: the node's wakeup is unchanged and it asked for nothing (node_mac.hpp).
  if (loop.mac->handle_update(now, update, actions_)) after_mac_call(loop_id, now);
  return true;
}

bool Simulation::on_large_state(const LoopRuntime& loop, mac::LoopId loop_id, Step step,
                                double norm_sq) {
  if (!result_.diverged) {
    result_.diverged = true;
    result_.divergence = fmt::format("loop {} ({}) diverged at step {}: |x|^2 = {:g}", loop_id,
                                     loop.counters.class_name, step + 1, norm_sq);
  }
  if (std::isfinite(norm_sq)) return true;
  ended_ = true;
  return false;
}

void Simulation::next_round(Step step) {
  sampling_cursor_ = 0;
  ++sampling_round_;
  // A relaxed load: the flag only has to be seen eventually, and promptly it is (one round).
  if (stop_.load(std::memory_order_relaxed)) throw_stopped(step);
}

void Simulation::throw_stopped(Step step) const {
  throw SimulationStopped(fmt::format("repetition {} stopped at step {} of {}", repetition_,
                                      step + 1, config_.step_count));
}

void Simulation::record_trace(const LoopRuntime& loop, mac::LoopId loop_id, Step step,
                              const mac::Data& update) {
  for (const mac::LoopId traced : config_.traced_loops) {
    if (traced != loop_id) continue;
    std::vector<double> x(update.state.begin(), update.state.end());
    if (!loop.general) {
      result_.trace.push_back(TraceRow{static_cast<std::uint16_t>(loop_id), step,
                                       scalar_loops_.age(loop.scalar), std::move(x),
                                       {scalar_loops_.estimate(loop.scalar)},
                                       {scalar_loops_.input(loop.scalar)}});
      continue;
    }
    const Vector& xh = loop.general->estimate();
    const Vector& u = loop.general->input();
    result_.trace.push_back(TraceRow{static_cast<std::uint16_t>(loop_id), step,
                                     loop.general->age(), std::move(x),
                                     std::vector<double>(xh.data(), xh.data() + xh.size()),
                                     std::vector<double>(u.data(), u.data() + u.size())});
  }
}

void Simulation::on_timer(RadioId radio, std::uint64_t generation, TimeNs now) {
  Radio& r = radios_[radio];
  if (generation != r.timer_generation) return;  // superseded by an earlier wakeup
  r.queued_at = kNoTimer;
  if (mac_pass_ && radio != 0 && loops_[radio - 1].beacon_cursor < deferred_end_) {
    // Set before the beacons the node is owed: their wakeup, if another, is queued now.
    catch_up(radio - 1, now);
    if (ended_ || r.queued_at != kNoTimer) return;
  }
  if (r.timer_at == kNoTimer) return;
  if (now < r.timer_at) {  // the wakeup moved later: its event, where it would have been
    r.queued_at = r.timer_at;
    ++r.timer_generation;
    events_.push_reserved(r.timer_at, EventKind::mac_timer, radio, r.timer_generation,
                          r.timer_sequence);
    return;
  }
  r.timer_at = kNoTimer;
  if (deferred_end_ > 0) {  // catch-ups may have re-armed timers
    if (now == last_fired_at_ && (r.lazy_sequence || last_fired_lazy_)) {
      fail_pass();
      return;
    }
    last_fired_at_ = now;
    last_fired_lazy_ = r.lazy_sequence;
    r.lazy_sequence = false;
  }
  if (radio == 0) {
    gateway_->handle_timer(now, actions_);
  } else {
    // A timer fires after the samples of its instant.
    if (mac_pass_) feed_node(radio - 1, now, true);
    nodes_[radio - 1]->handle_timer(now, actions_);
  }
  after_mac_call(radio, now);
}

inline Simulation::Begun Simulation::begin_transmission(RadioId radio, const Frame& frame, TimeNs now) {
  const TransmissionId id = medium_.begin_with_airtime(now, radio, airtime_of(frame));
  const TimeNs end = medium_.end_time(id);
  radios_[radio].free_at = end;
  ++result_.transmissions;
  if (radio != 0 && std::holds_alternative<mac::Data>(frame.payload)) {
    ++loops_[radio - 1].counters.transmissions;
  }
  return {id, end};
}

void Simulation::on_transmission_start(RadioId radio, TimeNs now) {
  Radio& r = radios_[radio];
  r.start_pending = false;
  if (r.waiting() == 0) return;
  r.sending = true;
  const Begun begun = begin_transmission(radio, frames_[r.front()], now);
  events_.push(begun.end, EventKind::transmission_end, radio, begun.id);
  if (r.waiting() > 0) schedule_start(radio, begun.end);
}

// The sender's frame stays in place while the receivers handle it: their calls add frames to
// the pool and to their own rings only (a receiver is never the sender).
void Simulation::on_transmission_end(RadioId sender, TransmissionId id, TimeNs now) {
  const Frame& frame = frames_[radios_[sender].front()];
  if (frame.header.destination == mac::broadcast_address) {
    if (!mac_pass_ || sender != 0 || !defer_beacon(id, frame, now)) {
      for (std::size_t r = 0; r < radios_.size(); ++r) {
        const auto receiver = static_cast<RadioId>(r);
        if (receiver == sender) continue;
        // Every node takes the beacons it is owed first, whether it receives this frame or not.
        if (mac_pass_ && receiver != 0 && loops_[receiver - 1].beacon_cursor < deferred_end_) {
          catch_up(receiver - 1, now);
        }
        if (medium_.outcome(id, receiver) == medium::Reception::received) hand_frame(receiver, frame, now);
      }
      if (mac_pass_) {
        deferred_base_ = deferred_end_;
        deferred_.clear();
        deferred_schedules_.clear();
      }
    }
  } else {
    end_unicast(sender, id, frame, now);
  }
  frames_.release(radios_[sender].release_front());
  after_transmission_end(now);
}

void Simulation::end_unicast(RadioId sender, TransmissionId id, const Frame& frame, TimeNs now) {
  const mac::NodeAddress destination = frame.header.destination;
  if (destination < radios_.size() && destination != sender) {
    const medium::Reception reception = medium_.outcome(id, destination);
    if (destination == 0 && sender != 0 && std::holds_alternative<mac::Data>(frame.payload)) {
      LoopResult& counters = loops_[sender - 1].counters;
      switch (reception) {
        case medium::Reception::received:
          ++counters.deliveries;
          ++result_.deliveries;
          break;
        case medium::Reception::collision:
          ++counters.collisions;
          ++result_.collisions;
          break;
        case medium::Reception::link_loss:
          ++counters.link_losses;
          break;
        case medium::Reception::half_duplex:
          ++counters.half_duplex_losses;
          break;
      }
    }
    if (reception == medium::Reception::received) hand_frame(destination, frame, now);
  }
}

inline void Simulation::after_transmission_end(TimeNs now) {
  // Every frame still in flight ends after now, so nothing asked later ended before now.
  if (++events_since_forget_ >= 1024) {
    events_since_forget_ = 0;
    medium_.forget_before(now);
  }
}

bool Simulation::handle_event_before(TimeNs sample_time) {
  if (events_.empty() || !before_sampling_instant(events_.top_time(), events_.top_kind(), sample_time)) {
    return false;
  }
  const Event event = events_.pop();
  switch (event.kind) {
    case EventKind::mac_timer:
      on_timer(static_cast<RadioId>(event.target), event.tag, event.time);
      break;
    case EventKind::transmission_start:
      on_transmission_start(static_cast<RadioId>(event.target), event.time);
      break;
    case EventKind::transmission_end:
      on_transmission_end(static_cast<RadioId>(event.target), event.tag, event.time);
      break;
    case EventKind::sampling_instant:
      break;  // never queued
  }
  return true;
}

void Simulation::run_rounds() {
  // The batched ideal engine replays a recording only of rounds with one sampling instant.
  if (delivery_log_ != nullptr) delivery_log_->one_sampling_instant = sampling_groups_.size() == 1;
  // Rounds left: every loop samples once per round.
  Step rounds_left = config_.step_count;
  const DurationNs period = config_.sample_period;
  const auto phase_of = [this](const SamplingGroup& group) {
    return loops_[sampling_order_[group.begin]].phase;
  };
  // The next sampling instant: group `sampled` at `sample_time`.
  SamplingGroup sampled = sampling_groups_[0];
  TimeNs sample_time = phase_of(sampled);
  while (rounds_left > 0 && !ended_) {
    if (handle_event_before(sample_time)) continue;
    const Step step = sampling_round_;
    const SamplingGroup sampling = sampled;
    const TimeNs now = sample_time;
    if (++sampling_cursor_ == sampling_groups_.size()) {
      --rounds_left;
      next_round(step);
    }
    sampled = sampling_groups_[sampling_cursor_];
    sample_time = phase_of(sampled) + sampling_round_ * period;
    on_sampling_group(sampling, step, now);
  }
}

// Each group (loops of one phase and period) on its own grid, phase + t · T_i for its steps
// t = 0 .. loop_step_count − 1: the next instant is the earliest group's, of equal instants the
// group first in sampling order (loops of one instant sample in (phase, period, index) order;
// in rounds, of one period, that is (phase, index)). The stop flag is read once per network
// period of simulated time.
void Simulation::run_own_grids() {
  if (delivery_log_ != nullptr) delivery_log_->one_sampling_instant = false;
  struct Grid {
    TimeNs next;
    std::uint32_t group;
    Step step;
    bool operator>(const Grid& other) const {
      return next != other.next ? next > other.next : group > other.group;
    }
  };
  std::vector<Grid> heap;
  std::vector<DurationNs> periods;
  std::vector<Step> step_counts;
  for (std::uint32_t g = 0; g < sampling_groups_.size(); ++g) {
    const std::uint32_t first = sampling_order_[sampling_groups_[g].begin];
    periods.push_back(loop_sample_period(config_, first));
    step_counts.push_back(loop_step_count(config_, first));
    if (step_counts.back() > 0) heap.push_back(Grid{loops_[first].phase, g, 0});
  }
  const auto later = [](const Grid& a, const Grid& b) { return a > b; };
  std::make_heap(heap.begin(), heap.end(), later);
  TimeNs stop_check_at = config_.sample_period;
  while (!heap.empty() && !ended_) {
    const Grid next = heap.front();
    if (handle_event_before(next.next)) continue;
    std::pop_heap(heap.begin(), heap.end(), later);
    heap.pop_back();
    if (next.next >= stop_check_at) {
      stop_check_at = next.next + config_.sample_period;
      if (stop_.load(std::memory_order_relaxed)) throw_stopped(next.step);
    }
    if (next.step + 1 < step_counts[next.group]) {
      const std::uint32_t first = sampling_order_[sampling_groups_[next.group].begin];
      heap.push_back(Grid{loops_[first].phase + (next.step + 1) * periods[next.group], next.group,
                          next.step + 1});
      std::push_heap(heap.begin(), heap.end(), later);
    }
    on_sampling_group(sampling_groups_[next.group], next.step, next.next);
  }
}

inline void Simulation::feed_samples(std::size_t k, Step end, bool checked) {
  LoopRuntime& loop = loops_[k];
  const auto radio = static_cast<RadioId>(k + 1);
  // update_.state holds the pass's placeholder (run_mac_pass); the rest is this sample's.
  mac::Data& update = update_;
  update.loop_id = static_cast<mac::LoopId>(k + 1);
  const DurationNs period = config_.sample_period;
  while (static_cast<Step>(loop.next_update_sequence) < end) {
    const Step first = loop.next_update_sequence;
    update.update_sequence = loop.next_update_sequence;
    update.generation_step = first;
    const auto count = static_cast<std::uint32_t>(end - first);
    // The node takes the run of samples in one call, up to the first that may have changed
    // something (NodeMac::handle_updates).
    const std::uint32_t quiet =
        loop.mac->handle_updates(loop.phase + first * period, period, count, update, actions_);
    if (quiet == count) {
      loop.next_update_sequence += count;
      return;
    }
    loop.next_update_sequence += quiet + 1;
    const TimeNs at = loop.phase + (first + quiet) * period;
    if (actions_.empty() && (!checked || wakeup_at(radio, at) == radios_[radio].timer_at)) {
      continue;
    }
    // What the sample asked for would have been queued at `at`, before events already handled.
    fail_pass();
    return;
  }
}

void Simulation::feed_node(std::size_t k, TimeNs bound, bool including_bound) {
  if (loops_[k].beacon_cursor < deferred_end_) catch_up(k, bound);
  // Samples at time t ≤ bound are those before bound + 1 (times are whole nanoseconds).
  feed_samples(k, samples_before(loops_[k], including_bound ? bound + 1 : bound), true);
}

void Simulation::fail_pass() {
  delivery_log_->mac_pass_failed = true;
  ended_ = true;
  actions_.clear();
}

bool Simulation::defer_beacon(TransmissionId id, const Frame& frame, TimeNs now) {
  const auto* beacon = std::get_if<mac::Beacon>(&frame.payload);
  // A schedule with a slot for every loop may name them all: handed to every node, the
  // beacon costs no more calls than its slots.
  if (beacon == nullptr || loops_.size() <= beacon->schedule.size()) return false;
  // The promise is the same for every node of the protocol: any one answers it.
  const std::optional<TimeNs> quiet = nodes_[0]->unnamed_quiet_until(now, frame);
  if (!quiet || *quiet <= now) return false;
  // A node owed beacons follows the last it took only until that one's quiet time.
  if (!deferred_.empty() && deferred_quiet_until_ <= now) return false;
  const std::optional<medium::IsolatedFrame> air = medium_.isolated(id);
  if (!air) return false;
  named_.clear();
  for (const mac::LoopId loop : beacon->schedule) {
    if (loop != mac::no_loop && loop <= loops_.size()) named_.push_back(loop);
  }
  std::sort(named_.begin(), named_.end());
  named_.erase(std::unique(named_.begin(), named_.end()), named_.end());
  for (const mac::LoopId loop : named_) catch_up(loop - 1, now);
  if (ended_) return true;
  const std::uint64_t index = deferred_end_++;
  deferred_.push_back(DeferredBeacon{*air, now, frame.header, beacon->frame_length_slots,
                                     beacon->slot_duration_us, beacon->slot_index,
                                     deferred_schedules_.size(), beacon->schedule.size()});
  deferred_schedules_.insert(deferred_schedules_.end(), beacon->schedule.begin(), beacon->schedule.end());
  deferred_quiet_until_ = *quiet;
  // The named loops in index order, as the event engine hands the frame to all.
  for (const mac::LoopId loop : named_) {
    loops_[loop - 1].beacon_cursor = index + 1;
    if (medium_.isolated_outcome(*air, loop) == medium::Reception::received) hand_frame(loop, frame, now);
  }
  trim_deferred();
  return true;
}

void Simulation::catch_up(std::size_t k, TimeNs now) {
  const std::uint64_t end = deferred_end_;
  const std::uint64_t first = loops_[k].beacon_cursor;
  if (first >= end) return;
  loops_[k].beacon_cursor = end;
  const auto radio = static_cast<RadioId>(k + 1);
  // The last deferred beacon the node received, and how many it received before that one.
  std::uint64_t last = end;
  std::uint64_t superseded = 0;
  if (medium_.lossless(0, radio)) {
    last = end - 1;
    superseded = end - 1 - first;
  } else {
    for (std::uint64_t g = end; g-- > first;) {
      if (medium_.isolated_outcome(deferred_[g - deferred_base_].air, radio) !=
          medium::Reception::received) {
        continue;
      }
      if (last == end) {
        last = g;
      } else {
        ++superseded;
      }
    }
  }
  if (last == end) return;  // it heard none of them
  const DeferredBeacon& beacon = deferred_[last - deferred_base_];
  // Its samples before that beacon, in whatever state (unnamed_quiet_until: they ask for
  // nothing after a deferred beacon, and the beacon sets what they may have changed).
  feed_samples(k, samples_before(loops_[k], beacon.arrival), false);
  if (ended_) return;
  mac::NodeMac& node = *nodes_[k];
  node.count_superseded_frames(superseded);
  if (!replayed_beacon_) replayed_beacon_ = std::make_unique<Frame>();
  mac::Beacon& replayed = std::get<mac::Beacon>(replayed_beacon_->payload);
  replayed_beacon_->header = beacon.header;
  replayed.frame_length_slots = beacon.frame_length_slots;
  replayed.slot_duration_us = beacon.slot_duration_us;
  replayed.slot_index = beacon.slot_index;
  const auto schedule = deferred_schedules_.begin() + static_cast<std::ptrdiff_t>(beacon.schedule_begin);
  replayed.schedule.assign(schedule, schedule + static_cast<std::ptrdiff_t>(beacon.schedule_size));
  node.handle_frame(beacon.arrival, *replayed_beacon_, actions_);
  const std::optional<TimeNs> wake = node.next_wakeup();
  if (!actions_.empty() || (wake && *wake < now)) {
    fail_pass();
    return;
  }
  const TimeNs at = wake ? *wake : kNoTimer;
  if (at != radios_[radio].timer_at) arm_timer(radio, at);
  radios_[radio].lazy_sequence = true;
}

void Simulation::trim_deferred() {
  if (deferred_.size() < deferred_trim_at_) return;
  std::uint64_t oldest = deferred_end_;
  for (const LoopRuntime& loop : loops_) oldest = std::min(oldest, loop.beacon_cursor);
  deferred_.erase(deferred_.begin(),
                  deferred_.begin() + static_cast<std::ptrdiff_t>(oldest - deferred_base_));
  deferred_base_ = oldest;
  // The schedules kept start at the first kept beacon's.
  const std::size_t dropped = deferred_.empty() ? deferred_schedules_.size() : deferred_.front().schedule_begin;
  deferred_schedules_.erase(deferred_schedules_.begin(),
                            deferred_schedules_.begin() + static_cast<std::ptrdiff_t>(dropped));
  for (DeferredBeacon& beacon : deferred_) beacon.schedule_begin -= dropped;
  deferred_trim_at_ = std::max<std::size_t>(64, 2 * deferred_.size());
}

void Simulation::run_mac_pass() {
  if (config_.step_count <= 0) return;
  const DurationNs period = config_.sample_period;
  TimeNs last_sample = 0;
  for (const LoopRuntime& loop : loops_) {
    last_sample = std::max(last_sample, loop.phase + (config_.step_count - 1) * period);
  }
  const double placeholder = 0.0;  // the state every update carries: the MAC never reads it
  update_.state.assign(&placeholder, &placeholder + 1);
  // The stop flag once per sampling period of simulated time, as the rounds read it.
  TimeNs stop_check_at = period;
  while (!ended_) {
    const bool direct =
        direct_.active && events_.precedes_all(direct_.time, direct_.kind, direct_.sequence);
    if (!direct && events_.empty()) break;
    const TimeNs next = direct ? direct_.time : events_.top_time();
    if (next >= stop_check_at) {
      stop_check_at = next + period;
      if (stop_.load(std::memory_order_relaxed)) throw_stopped(next / period);
    }
    if (!direct) {
      if (!handle_event_before(last_sample)) break;
      continue;
    }
    if (!before_sampling_instant(next, direct_.kind, last_sample)) break;
    on_direct_event();
  }
  for (std::size_t k = 0; k < loops_.size() && !ended_; ++k) feed_node(k, last_sample, true);
}

RunResult Simulation::run() {
  gateway_->start(0, actions_);
  after_mac_call(0, 0);
  sampling_order_.resize(loops_.size());
  for (std::size_t i = 0; i < loops_.size(); ++i)
    sampling_order_[i] = static_cast<std::uint32_t>(i);
  // By phase, then (with periods of their own) by period, then by index: loops of one phase and
  // period form one group (with one period for all: of one phase).
  std::stable_sort(sampling_order_.begin(), sampling_order_.end(),
                   [this](std::uint32_t a, std::uint32_t b) {
                     if (loops_[a].phase != loops_[b].phase) return loops_[a].phase < loops_[b].phase;
                     return loop_sample_period(config_, a) < loop_sample_period(config_, b);
                   });
  for (std::uint32_t i = 0; i < sampling_order_.size(); ++i) {
    if (i == 0 || loops_[sampling_order_[i]].phase != loops_[sampling_order_[i - 1]].phase ||
        loop_sample_period(config_, sampling_order_[i]) !=
            loop_sample_period(config_, sampling_order_[i - 1])) {
      sampling_groups_.push_back(SamplingGroup{i, i});
    }
    ++sampling_groups_.back().end;
  }
  if (mac_pass_) {
    run_mac_pass();
  } else if (loop_sample_periods(config_).empty()) {
    run_rounds();
  } else {
    run_own_grids();
  }
  std::vector<LoopMetrics> metrics;
  metrics.reserve(loops_.size());
  for (std::size_t i = 0; i < loops_.size(); ++i) {
    const LoopRuntime& loop = loops_[i];
    const LoopMetrics& m = loop.general ? loop.general->metrics() : scalar_loops_.metrics(loop.scalar);
    metrics.push_back(m);
    LoopResult& out = result_.loops[i];
    out = loop.counters;
    static_cast<KpiMeans&>(out) = m.means();
    result_.steps_simulated = std::max(
        result_.steps_simulated, loop.general ? loop.general->step() : scalar_loops_.step(loop.scalar));
  }
  for (LoopResult& out : result_.loops) {
    out.delivery_share = result_.deliveries > 0 ? static_cast<double>(out.deliveries) /
                                                      static_cast<double>(result_.deliveries)
                                                : 0.0;
  }
  result_.network = network_metrics(metrics);
  // The gateway measured its poll round trips (mac/mac_stats.hpp).
  const mac::MacStats& gateway = gateway_->stats();
  result_.poll_round_trips = gateway.poll_round_trips;
  result_.mean_poll_round_trip_ms = gateway.mean_poll_round_trip_ns() * 1e-6;
  result_.max_poll_round_trip_ms = to_milliseconds(gateway.poll_round_trip_max_ns);
  result_.poll_timeouts = gateway.poll_timeouts;
  result_.late_poll_answers = gateway.late_poll_answers;
  return result_;
}

}  // namespace

RunResult simulate(const SimulationConfig& config, std::uint64_t repetition,
                   const std::atomic<bool>& stop) {
  if (std::optional<RunResult> batched = simulate_batched_ideal(config, repetition, stop)) return *std::move(batched);
  if (std::optional<RunResult> passed = simulate_mac_pass(config, repetition, stop)) return *std::move(passed);
  return Simulation(config, repetition, stop, nullptr).run();
}

RunResult simulate_events(const SimulationConfig& config, std::uint64_t repetition,
                          const std::atomic<bool>& stop, DeliveryLog* log) {
  return Simulation(config, repetition, stop, log).run();
}

}  // namespace ncsmac::sim
