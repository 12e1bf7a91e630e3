// The sans-I/O contract of every protocol's machines, and of every scheduling policy on both
// scheduled mechanisms, observed inside real simulator runs (lab preset, N = 5, 2 s): a
// recording wrapper decorates the factory's NodeMac and GatewayMac and checks, after every
// call returns,
//   - deadlines move forward: next_wakeup() never lies before the `now` of that call (the
//     simulator clamps such a value to now, so a run alone would not show it), and the runtime
//     calls handle_timer only once it is due;
//   - who may send data, and from which entry point, by the protocol's registered mechanism:
//     slotted nodes (SA, ADRA, beacon schedule) only from handle_timer or handle_frame(beacon),
//     ALOHA nodes only from handle_update, polling nodes only from handle_frame(poll); a
//     gateway never sends data;
//   - a handle_update that returns false changed neither next_wakeup() nor the actions (the
//     simulator then skips re-reading them);
//   - the same seed and repetition give the same action trace.
#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "ncsmac/mac/policy_registry.hpp"
#include "ncsmac/sim/simulator.hpp"
#include "sim/sim_test_support.hpp"

namespace ncsmac::sim {
namespace {

using testing::all_protocols;
using testing::make_config;
using testing::spec_of;

enum class Call : std::uint8_t { start, update, frame, timer };

struct Action {
  std::uint32_t machine = 0;  // 0: gateway, i: loop i's node
  Call call = Call::start;
  TimeNs now = 0;
  mac::FrameType received = mac::FrameType::data;  // for Call::frame
  std::vector<mac::Frame> sent;
  std::vector<mac::Data> delivered;
  std::optional<TimeNs> wakeup;
  friend bool operator==(const Action&, const Action&) = default;
};

struct Recorder {
  std::vector<Action> actions;
  std::vector<std::string> violations;

  // The runtime calls handle_timer only when now ≥ next_wakeup() (mac/node_mac.hpp).
  void check_timer_due(std::uint32_t machine, TimeNs now, std::optional<TimeNs> wakeup) {
    if (!wakeup || *wakeup > now) {
      std::ostringstream message;
      message << "machine " << machine << " got handle_timer at " << now << " ns before its wakeup "
              << (wakeup ? std::to_string(*wakeup) : "none");
      violations.push_back(message.str());
    }
  }

  // A handle_update that returned false promised: next_wakeup() unchanged, no actions added.
  void check_unchanged(std::uint32_t machine, TimeNs now, std::optional<TimeNs> wakeup_before,
                       std::optional<TimeNs> wakeup_after, const mac::MacActions& out,
                       std::size_t sent_before, std::size_t delivered_before) {
    if (wakeup_before == wakeup_after && out.transmit.size() == sent_before &&
        out.deliver.size() == delivered_before) {
      return;
    }
    std::ostringstream message;
    message << "machine " << machine << " handle_update at " << now
            << " ns returned false (nothing changed) but changed its wakeup or its actions";
    violations.push_back(message.str());
  }

  void record(std::uint32_t machine, Call call, TimeNs now, const mac::Frame* frame,
              const mac::MacActions& before_size_source, std::size_t sent_before,
              std::size_t delivered_before, std::optional<TimeNs> wakeup) {
    Action a;
    a.machine = machine;
    a.call = call;
    a.now = now;
    if (frame != nullptr) a.received = frame->type();
    a.sent.assign(before_size_source.transmit.begin() + static_cast<std::ptrdiff_t>(sent_before),
                  before_size_source.transmit.end());
    a.delivered.assign(
        before_size_source.deliver.begin() + static_cast<std::ptrdiff_t>(delivered_before),
        before_size_source.deliver.end());
    a.wakeup = wakeup;
    if (wakeup && *wakeup < now) {
      std::ostringstream message;
      message << "machine " << machine << " call " << static_cast<int>(call) << " at " << now
              << " ns left next_wakeup " << *wakeup << " ns in the past";
      violations.push_back(message.str());
    }
    actions.push_back(std::move(a));
  }
};

class RecordingNode final : public mac::NodeMac {
 public:
  RecordingNode(std::unique_ptr<mac::NodeMac> inner, std::shared_ptr<Recorder> recorder)
      : inner_(std::move(inner)), recorder_(std::move(recorder)) {}
  bool handle_update(TimeNs now, const mac::Data& update, mac::MacActions& out) override {
    const std::size_t s = out.transmit.size(), d = out.deliver.size();
    const std::optional<TimeNs> wakeup_before = next_wakeup();
    const bool changed = inner_->handle_update(now, update, out);
    if (!changed) recorder_->check_unchanged(loop(), now, wakeup_before, next_wakeup(), out, s, d);
    recorder_->record(loop(), Call::update, now, nullptr, out, s, d, next_wakeup());
    return changed;
  }
  void handle_frame(TimeNs now, const mac::Frame& frame, mac::MacActions& out) override {
    const std::size_t s = out.transmit.size(), d = out.deliver.size();
    inner_->handle_frame(now, frame, out);
    recorder_->record(loop(), Call::frame, now, &frame, out, s, d, next_wakeup());
  }
  void handle_timer(TimeNs now, mac::MacActions& out) override {
    recorder_->check_timer_due(loop(), now, next_wakeup());
    const std::size_t s = out.transmit.size(), d = out.deliver.size();
    inner_->handle_timer(now, out);
    recorder_->record(loop(), Call::timer, now, nullptr, out, s, d, next_wakeup());
  }
  std::optional<TimeNs> next_wakeup() const override { return inner_->next_wakeup(); }
  mac::LoopId loop() const override { return inner_->loop(); }

 private:
  std::unique_ptr<mac::NodeMac> inner_;
  std::shared_ptr<Recorder> recorder_;
};

class RecordingGateway final : public mac::GatewayMac {
 public:
  RecordingGateway(std::unique_ptr<mac::GatewayMac> inner, std::shared_ptr<Recorder> recorder)
      : inner_(std::move(inner)), recorder_(std::move(recorder)) {}
  void start(TimeNs now, mac::MacActions& out) override {
    const std::size_t s = out.transmit.size(), d = out.deliver.size();
    inner_->start(now, out);
    recorder_->record(0, Call::start, now, nullptr, out, s, d, next_wakeup());
  }
  void handle_frame(TimeNs now, const mac::Frame& frame, mac::MacActions& out) override {
    const std::size_t s = out.transmit.size(), d = out.deliver.size();
    inner_->handle_frame(now, frame, out);
    recorder_->record(0, Call::frame, now, &frame, out, s, d, next_wakeup());
  }
  void handle_timer(TimeNs now, mac::MacActions& out) override {
    recorder_->check_timer_due(0, now, next_wakeup());
    const std::size_t s = out.transmit.size(), d = out.deliver.size();
    inner_->handle_timer(now, out);
    recorder_->record(0, Call::timer, now, nullptr, out, s, d, next_wakeup());
  }
  std::optional<TimeNs> next_wakeup() const override { return inner_->next_wakeup(); }

 private:
  std::unique_ptr<mac::GatewayMac> inner_;
  std::shared_ptr<Recorder> recorder_;
};

// A case is a registered protocol ("pmef") or a scheduled protocol with another registered
// policy in place of its own ("pmef+whittle", protocol.policy).
std::string protocol_of_case(const std::string& name) {
  return name.substr(0, name.find('+'));
}

mac::ProtocolSpec spec_of_case(const std::string& name) {
  mac::ProtocolSpec spec = spec_of(protocol_of_case(name));
  if (const std::size_t plus = name.find('+'); plus != std::string::npos) {
    spec.policy = name.substr(plus + 1);
  }
  return spec;
}

// Every protocol, and every policy that is no protocol's own on one protocol of each scheduled
// mechanism (the first registered: RR for the beacon schedule, WiFresh for polling), so each
// policy runs on both mechanisms.
std::vector<std::string> all_cases() {
  std::vector<std::string> cases = all_protocols();
  for (const mac::PolicyInfo& policy : mac::registered_policies()) {
    bool own = false;
    for (const mac::ProtocolInfo& protocol : mac::registered_protocols()) {
      own = own || protocol.policy == policy.name;
    }
    if (own) continue;
    for (const mac::Mechanism mechanism :
         {mac::Mechanism::beacon_schedule, mac::Mechanism::polling}) {
      for (const mac::ProtocolInfo& protocol : mac::registered_protocols()) {
        if (protocol.mechanism != mechanism) continue;
        cases.push_back(std::string(protocol.name) + "+" + std::string(policy.name));
        break;
      }
    }
  }
  return cases;
}

// The config of case `name` with every machine wrapped, recording into `recorder`.
SimulationConfig recorded_config(const std::string& name,
                                 const std::shared_ptr<Recorder>& recorder) {
  SimulationConfig config = make_config(5, spec_of_case(name), "lab", {"easy", "mid", "hard"});
  config.step_count = 200;  // 2 s at 100 Hz
  config.window = EvaluationWindow{21, 199};
  // ALOHA's hard loop passes the default divergence threshold within these steps (the run
  // goes on, flagged); the contract wants runs of unflagged loops, so only a non-finite state
  // would flag one here.
  config.divergence_threshold = std::numeric_limits<double>::infinity();
  NodeFactory node = config.make_node;
  GatewayFactory gateway = config.make_gateway;
  config.make_node = [node, recorder](mac::LoopId loop, RandomStream rng) {
    return std::make_unique<RecordingNode>(node(loop, std::move(rng)), recorder);
  };
  config.make_gateway = [gateway, recorder](const GatewayContext& context, RandomStream rng) {
    return std::make_unique<RecordingGateway>(gateway(context, std::move(rng)), recorder);
  };
  return config;
}

bool is_data(const mac::Frame& frame) {
  return frame.type() == mac::FrameType::data;
}

// Whether a node of protocol `name` may emit a data frame from this call, by its mechanism
// (mac/protocol_registry.hpp).
bool may_send_data(const std::string& name, const Action& a) {
  switch (mac::find_protocol(protocol_of_case(name))->mechanism) {
    case mac::Mechanism::pure_aloha:
      return a.call == Call::update;
    case mac::Mechanism::slotted_aloha:
    case mac::Mechanism::adra:
    case mac::Mechanism::beacon_schedule:
      return a.call == Call::timer ||
             (a.call == Call::frame && a.received == mac::FrameType::beacon);
    case mac::Mechanism::polling:
      return a.call == Call::frame && a.received == mac::FrameType::poll;
  }
  return false;
}

class ProtocolContract : public ::testing::TestWithParam<std::string> {};

TEST_P(ProtocolContract, DeadlinesMoveForwardAndDataComesFromTheRightCalls) {
  const std::string& name = GetParam();
  auto recorder = std::make_shared<Recorder>();
  const RunResult result = simulate(recorded_config(name, recorder), 0);
  EXPECT_FALSE(result.diverged);
  EXPECT_TRUE(recorder->violations.empty())
      << recorder->violations.size() << " violations, first: " << recorder->violations.front();
  std::size_t data_frames = 0;
  std::size_t node_calls = 0;
  std::size_t gateway_calls = 0;
  for (const Action& a : recorder->actions) {
    (a.machine == 0 ? gateway_calls : node_calls) += 1;
    for (const mac::Frame& frame : a.sent) {
      if (!is_data(frame)) continue;
      ASSERT_NE(a.machine, 0u) << "a gateway sent a data frame at " << a.now;
      ++data_frames;
      ASSERT_TRUE(may_send_data(name, a))
          << "node " << a.machine << " sent data from call " << static_cast<int>(a.call)
          << " (received " << mac::name(a.received) << ") at " << a.now << " ns";
      const auto& payload = std::get<mac::Data>(frame.payload);
      EXPECT_EQ(payload.loop_id, a.machine);
      EXPECT_EQ(frame.header.destination, mac::gateway_address);
    }
    if (a.machine != 0) {
      EXPECT_TRUE(a.delivered.empty()) << "only a gateway delivers updates";
    }
  }
  EXPECT_GT(node_calls, 0u);
  EXPECT_GT(gateway_calls, 0u);
  // The wrappers saw every data frame that went on the air (some may still sit in a queue).
  std::uint64_t on_air = 0;
  for (const LoopResult& loop : result.loops) on_air += loop.transmissions;
  EXPECT_GE(data_frames, on_air);
  EXPECT_LE(data_frames, on_air + 2 * result.loops.size());
  EXPECT_GT(on_air, 0u);
}

TEST_P(ProtocolContract, SameSeedGivesTheSameActionTrace) {
  const std::string& name = GetParam();
  auto first = std::make_shared<Recorder>();
  auto second = std::make_shared<Recorder>();
  auto other = std::make_shared<Recorder>();
  simulate(recorded_config(name, first), 4);
  simulate(recorded_config(name, second), 4);
  simulate(recorded_config(name, other), 5);
  ASSERT_EQ(first->actions.size(), second->actions.size());
  for (std::size_t i = 0; i < first->actions.size(); ++i) {
    ASSERT_TRUE(first->actions[i] == second->actions[i]) << "action " << i << " differs";
  }
  // A different repetition (other phases, jitter, noise) gives another trace.
  EXPECT_FALSE(first->actions == other->actions);
}

// The checks can fail: a node that sends each update at once from handle_update, asks for a
// timer 1 ms in the past and claims that the call changed nothing breaks all three rules for a
// slotted protocol.
class BrokenNode final : public mac::NodeMac {
 public:
  explicit BrokenNode(mac::LoopId loop) : loop_(loop) {}
  bool handle_update(TimeNs now, const mac::Data& update, mac::MacActions& out) override {
    out.transmit.push_back(
        mac::Frame{mac::MacHeader{0, mac::node_address(loop_), mac::gateway_address}, update});
    wake_ = now - kMillisecond;
    return false;
  }
  void handle_frame(TimeNs, const mac::Frame&, mac::MacActions&) override {}
  void handle_timer(TimeNs, mac::MacActions&) override { wake_.reset(); }
  std::optional<TimeNs> next_wakeup() const override { return wake_; }
  mac::LoopId loop() const override { return loop_; }

 private:
  mac::LoopId loop_;
  std::optional<TimeNs> wake_;
};

TEST(ProtocolContractChecks, CatchABrokenNode) {
  auto recorder = std::make_shared<Recorder>();
  SimulationConfig config = recorded_config("slotted_aloha", recorder);
  config.make_node = [recorder](mac::LoopId loop, RandomStream) {
    return std::make_unique<RecordingNode>(std::make_unique<BrokenNode>(loop), recorder);
  };
  simulate(config, 0);
  EXPECT_FALSE(recorder->violations.empty());
  std::size_t false_claims = 0;
  for (const std::string& violation : recorder->violations) {
    if (violation.find("returned false") != std::string::npos) ++false_claims;
  }
  EXPECT_GT(false_claims, 0u);
  std::size_t wrong_origin = 0;
  for (const Action& a : recorder->actions) {
    for (const mac::Frame& frame : a.sent) {
      if (a.machine != 0 && is_data(frame) && !may_send_data("slotted_aloha", a)) {
        ++wrong_origin;
      }
    }
  }
  EXPECT_GT(wrong_origin, 0u);
}

INSTANTIATE_TEST_SUITE_P(AllProtocols, ProtocolContract, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string name = param.param;
                           if (const std::size_t plus = name.find('+'); plus != std::string::npos) {
                             name.replace(plus, 1, "_with_");
                           }
                           return name;
                         });

}  // namespace
}  // namespace ncsmac::sim
