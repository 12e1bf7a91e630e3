// The time contract of every registered protocol's machines (mac/time_contract.hpp): after a
// call at 10 ms, a call at 9 ms into any entry point of the gateway or a node throws
// std::logic_error naming the machine, the call and both times; the same `now` again is fine,
// and the failed call changed nothing (a call at 10 ms still works).
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/core/linalg.hpp"
#include "ncsmac/core/random_stream.hpp"
#include "ncsmac/core/time.hpp"
#include "ncsmac/mac/frame.hpp"
#include "ncsmac/mac/protocol_factory.hpp"
#include "ncsmac/mac/protocol_registry.hpp"

namespace ncsmac::mac {
namespace {

constexpr std::size_t kLoops = 4;
constexpr DurationNs kSamplePeriod = 10 * kMillisecond;

ProtocolSpec spec_of(const std::string& protocol) {
  ProtocolSpec spec;
  spec.name = protocol;
  return spec;
}

std::vector<std::string> protocol_names() {
  std::vector<std::string> names;
  for (const ProtocolInfo& protocol : registered_protocols()) names.emplace_back(protocol.name);
  return names;
}

class TimeContract : public ::testing::TestWithParam<std::string> {};

// `call` must throw the time contract's std::logic_error naming `who` and both times.
void expect_time_error(const std::function<void()>& call, const std::string& who) {
  try {
    call();
    ADD_FAILURE() << who << ": no error for a decreasing now";
  } catch (const std::logic_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(who), std::string::npos) << message;
    EXPECT_NE(message.find("9000000 ns"), std::string::npos) << message;
    EXPECT_NE(message.find("10000000 ns"), std::string::npos) << message;
  }
}

TEST_P(TimeContract, TimeGoingBackIsAClearErrorAtTheCall) {
  const ProtocolFactory factory(spec_of(GetParam()), MacNetwork{kLoops, kSamplePeriod});
  const ErrorModel model(Matrix::Constant(1, 1, 1.1), Matrix::Constant(1, 1, 1.0));
  std::vector<const ErrorModel*> models;
  if (factory.needs_error_models()) models.assign(kLoops, &model);
  constexpr TimeNs later = 10 * kMillisecond;
  constexpr TimeNs earlier = 9 * kMillisecond;
  Data update;
  update.loop_id = 1;
  update.state = {0.5};
  const Frame data{MacHeader{0, node_address(1), gateway_address}, update};
  const Frame poll{MacHeader{0, gateway_address, node_address(1)}, Poll{1}};
  MacActions out;

  const std::unique_ptr<GatewayMac> gateway = factory.make_gateway(models);
  gateway->start(later, out);
  gateway->handle_frame(later, data, out);  // the same now again is fine
  expect_time_error([&] { gateway->handle_frame(earlier, data, out); }, "Gateway");
  expect_time_error([&] { gateway->handle_timer(earlier, out); }, "Gateway");
  EXPECT_NO_THROW(gateway->handle_timer(later, out));  // the error changed nothing

  const std::unique_ptr<NodeMac> node = factory.make_node(1, RandomStream(1, StreamPurpose::mac_node, 1));
  node->handle_update(later, update, out);
  expect_time_error([&] { node->handle_update(earlier, update, out); }, "of loop 1");
  expect_time_error([&] { node->handle_frame(earlier, poll, out); }, "of loop 1");
  expect_time_error([&] { node->handle_timer(earlier, out); }, "of loop 1");
  EXPECT_NO_THROW(node->handle_frame(later, poll, out));

  const std::unique_ptr<GatewayMac> late_start = factory.make_gateway(models);
  late_start->handle_frame(later, data, out);
  expect_time_error([&] { late_start->start(earlier, out); }, "Gateway: start");
}

INSTANTIATE_TEST_SUITE_P(AllProtocols, TimeContract, ::testing::ValuesIn(protocol_names()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           return param.param;
                         });

}  // namespace
}  // namespace ncsmac::mac
