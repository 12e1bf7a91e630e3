#include "ncsmac/experiment/run_result_codec.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace ncsmac::experiment {
namespace {

// The first eight bytes: reads back as this value only on a machine of the same byte order.
constexpr std::uint64_t kByteOrderMarker = 0x6e63736d61630102ULL;

// A size check of the encoded records on the common 64-bit Linux ABI: a field added to one of
// them changes its size (unless it fits in padding) and stops the build here until the codec
// below encodes it too; the codec test's hand-filled result catches the rest.
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(KpiMeans) == 48, "KpiMeans changed: encode the new field in run_result_codec.cpp");
static_assert(sizeof(sim::LoopResult) == 128, "LoopResult changed: encode the new field in run_result_codec.cpp");
static_assert(sizeof(sim::TraceRow) == 96, "TraceRow changed: encode the new field in run_result_codec.cpp");
static_assert(sizeof(sim::RunResult) == 216, "RunResult changed: encode the new field in run_result_codec.cpp");
#endif

class Writer {
 public:
  template <typename T>
  void scalar(T value) {
    static_assert(std::is_arithmetic_v<T>);
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out_.append(bytes, sizeof(T));
  }
  void text(const std::string& value) {
    scalar<std::uint64_t>(value.size());
    out_.append(value);
  }
  void reals(const std::vector<double>& values) {
    scalar<std::uint64_t>(values.size());
    for (const double v : values) scalar(v);
  }
  void means(const KpiMeans& m) {
    scalar(m.mean_aoi);
    scalar(m.mean_mse);
    scalar(m.mean_nmse);
    scalar(m.mean_estimation_error_sq);
    scalar(m.mean_lqg_cost);
    scalar(m.max_aoi);
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  T scalar() {
    static_assert(std::is_arithmetic_v<T>);
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  std::size_t count(std::size_t bytes_each) {
    const auto n = scalar<std::uint64_t>();
    // A count the rest of the bytes cannot hold is a damaged encoding, not a huge allocation.
    if (bytes_each > 0 && n > (bytes_.size() - at_) / bytes_each) fail("a count exceeds the bytes left");
    return static_cast<std::size_t>(n);
  }
  std::string text() {
    const std::size_t n = count(1);
    std::string value(bytes_.substr(at_, n));
    at_ += n;
    return value;
  }
  std::vector<double> reals() {
    std::vector<double> values(count(sizeof(double)));
    for (double& v : values) v = scalar<double>();
    return values;
  }
  void means(KpiMeans& m) {
    m.mean_aoi = scalar<double>();
    m.mean_mse = scalar<double>();
    m.mean_nmse = scalar<double>();
    m.mean_estimation_error_sq = scalar<double>();
    m.mean_lqg_cost = scalar<double>();
    m.max_aoi = scalar<Step>();
  }
  void finish() const {
    if (at_ != bytes_.size()) fail("bytes left over after the result");
  }

 private:
  void need(std::size_t n) const {
    if (bytes_.size() - at_ < n) fail("cut short");
  }
  [[noreturn]] static void fail(const char* what) {
    throw std::runtime_error(std::string("a repetition's result received from another process is damaged: ") + what);
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
};

}  // namespace

std::string encode_run_result(const sim::RunResult& result) {
  Writer w;
  w.scalar(kByteOrderMarker);
  w.scalar(result.repetition);
  w.scalar<std::uint64_t>(result.loops.size());
  for (const sim::LoopResult& loop : result.loops) {
    w.means(loop);
    w.text(loop.class_name);
    w.scalar(loop.transmissions);
    w.scalar(loop.deliveries);
    w.scalar(loop.collisions);
    w.scalar(loop.link_losses);
    w.scalar(loop.half_duplex_losses);
    w.scalar(loop.delivery_share);
  }
  w.means(result.network);
  w.scalar(result.transmissions);
  w.scalar(result.deliveries);
  w.scalar(result.collisions);
  w.scalar(result.poll_round_trips);
  w.scalar(result.mean_poll_round_trip_ms);
  w.scalar(result.max_poll_round_trip_ms);
  w.scalar(result.poll_timeouts);
  w.scalar(result.late_poll_answers);
  w.scalar<std::uint8_t>(result.diverged ? 1 : 0);
  w.text(result.divergence);
  w.scalar(result.steps_simulated);
  w.scalar<std::uint64_t>(result.trace.size());
  for (const sim::TraceRow& row : result.trace) {
    w.scalar(row.loop);
    w.scalar(row.step);
    w.scalar(row.age);
    w.reals(row.state);
    w.reals(row.estimate);
    w.reals(row.input);
  }
  return w.take();
}

sim::RunResult decode_run_result(std::string_view bytes) {
  Reader r(bytes);
  if (bytes.size() < sizeof(kByteOrderMarker) || r.scalar<std::uint64_t>() != kByteOrderMarker) {
    throw std::runtime_error(
        "a repetition's result received from another process does not start with this build's marker: "
        "every rank must run the same ncsmac on machines of the same byte order");
  }
  sim::RunResult result;
  result.repetition = r.scalar<std::uint64_t>();
  // The smallest encoded loop: its means, an empty class name and its six counters.
  constexpr std::size_t kMinLoopBytes = 6 * 8 + 8 + 6 * 8;
  result.loops.resize(r.count(kMinLoopBytes));
  for (sim::LoopResult& loop : result.loops) {
    r.means(loop);
    loop.class_name = r.text();
    loop.transmissions = r.scalar<std::uint64_t>();
    loop.deliveries = r.scalar<std::uint64_t>();
    loop.collisions = r.scalar<std::uint64_t>();
    loop.link_losses = r.scalar<std::uint64_t>();
    loop.half_duplex_losses = r.scalar<std::uint64_t>();
    loop.delivery_share = r.scalar<double>();
  }
  r.means(result.network);
  result.transmissions = r.scalar<std::uint64_t>();
  result.deliveries = r.scalar<std::uint64_t>();
  result.collisions = r.scalar<std::uint64_t>();
  result.poll_round_trips = r.scalar<std::uint64_t>();
  result.mean_poll_round_trip_ms = r.scalar<double>();
  result.max_poll_round_trip_ms = r.scalar<double>();
  result.poll_timeouts = r.scalar<std::uint64_t>();
  result.late_poll_answers = r.scalar<std::uint64_t>();
  result.diverged = r.scalar<std::uint8_t>() != 0;
  result.divergence = r.text();
  result.steps_simulated = r.scalar<Step>();
  // The smallest encoded trace row: loop, step, age and three empty vectors.
  constexpr std::size_t kMinRowBytes = 2 + 8 + 8 + 3 * 8;
  result.trace.resize(r.count(kMinRowBytes));
  for (sim::TraceRow& row : result.trace) {
    row.loop = r.scalar<std::uint16_t>();
    row.step = r.scalar<Step>();
    row.age = r.scalar<Step>();
    row.state = r.reals();
    row.estimate = r.reals();
    row.input = r.reals();
  }
  r.finish();
  return result;
}

}  // namespace ncsmac::experiment
