#include "channel_mixer_impl.h"

#include <gnuradio/io_signature.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>

namespace gr::ncsmac {
namespace {

// The noise: one table of Gaussian samples, read by each receiver in blocks of kNoiseBlock
// samples from an offset hashed from (seed, receiver, block index), so a receiver's noise is a
// function of the absolute sample index alone, whatever sizes the work calls have, and costs
// a multiply-add, not a draw, per sample.
constexpr std::int64_t kNoiseTable = std::int64_t{1} << 20;  // 8 MiB, 1 s at 1 MS/s
constexpr std::int64_t kNoiseBlock = 4096;

// SplitMix64's finaliser: a 64-bit hash.
std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

void check(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

}  // namespace

channel_mixer::sptr channel_mixer::make(int radio_count, const std::vector<double>& gain_db,
                                        const std::vector<std::int64_t>& delay_samples,
                                        const std::vector<double>& noise_amplitude,
                                        std::uint64_t seed, double sample_rate_hz, bool realtime,
                                        std::int64_t length_samples, double chunk_s,
                                        int flush_samples) {
  return gnuradio::make_block_sptr<channel_mixer_impl>(
      radio_count, gain_db, delay_samples, noise_amplitude, seed, sample_rate_hz, realtime,
      length_samples, chunk_s, flush_samples);
}

channel_mixer_impl::channel_mixer_impl(int radio_count, const std::vector<double>& gain_db,
                                       const std::vector<std::int64_t>& delay_samples,
                                       const std::vector<double>& noise_amplitude,
                                       std::uint64_t seed, double sample_rate_hz, bool realtime,
                                       std::int64_t length_samples, double chunk_s,
                                       int flush_samples)
    : gr::block("ncsmac_channel_mixer", gr::io_signature::make(0, 0, 0),
                gr::io_signature::make(radio_count, radio_count, sizeof(gr_complex))),
      radios_(radio_count),
      sample_rate_hz_(sample_rate_hz),
      realtime_(realtime),
      length_samples_(length_samples),
      chunk_(std::max<std::int64_t>(1, static_cast<std::int64_t>(chunk_s * sample_rate_hz))),
      flush_(flush_samples) {
  const auto links = static_cast<std::size_t>(radio_count) * static_cast<std::size_t>(radio_count);
  check(radio_count >= 2 && radio_count <= 1024,
        "radio_count: " + std::to_string(radio_count) + "; allowed: an integer 2..1024");
  check(gain_db.size() == links, "gain_db: " + std::to_string(gain_db.size()) +
                                     " values; allowed: radio_count² rows [sender][receiver]");
  check(delay_samples.size() == links &&
            std::all_of(delay_samples.begin(), delay_samples.end(),
                        [](std::int64_t d) { return d >= 0; }),
        "delay_samples: allowed: radio_count² whole numbers >= 0");
  check(noise_amplitude.size() == static_cast<std::size_t>(radio_count) &&
            std::all_of(noise_amplitude.begin(), noise_amplitude.end(),
                        [](double a) { return std::isfinite(a) && a >= 0; }),
        "noise_amplitude: allowed: a number >= 0 per radio");
  check(sample_rate_hz > 0, "sample_rate_hz: allowed: > 0");
  check(flush_samples >= 0, "flush_samples: allowed: an integer >= 0");
  amplitude_.resize(links);
  for (std::size_t k = 0; k < links; ++k) {
    const bool own = k / static_cast<std::size_t>(radio_count) ==
                     k % static_cast<std::size_t>(radio_count);
    amplitude_[k] = own || !std::isfinite(gain_db[k])
                        ? 0.0F
                        : static_cast<float>(std::pow(10.0, gain_db[k] / 20.0));
  }
  delay_ = delay_samples;
  for (double a : noise_amplitude) noise_std_.push_back(static_cast<float>(a / std::sqrt(2.0)));
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)};
  std::mt19937_64 table_rng(sequence);
  std::normal_distribution<float> gaussian;
  noise_table_.resize(static_cast<std::size_t>(kNoiseTable));
  for (gr_complex& z : noise_table_) {
    const float re = gaussian(table_rng);
    z = gr_complex(re, gaussian(table_rng));
  }
  noise_key_ = table_rng();
  phase_rng_.seed(table_rng());
  const auto r = static_cast<std::size_t>(radio_count);
  pending_.resize(r);
  gates_.resize(r);
  deaf_.resize(r);
  busy_until_.assign(r, 0);
  counts_.delivered.assign(r, 0);
  message_port_register_in(pmt::mp("bursts"));
  set_msg_handler(pmt::mp("bursts"), [this](const pmt::pmt_t& m) { handle_burst(m); });
}

void channel_mixer_impl::handle_burst(const pmt::pmt_t& message) {
  const auto malformed = [this] {
    const std::lock_guard lock(mutex_);
    ++counts_.malformed;
  };
  if (!pmt::is_pair(message) || !pmt::is_dict(pmt::car(message)) ||
      !pmt::is_c32vector(pmt::cdr(message)))
    return malformed();
  const pmt::pmt_t meta = pmt::car(message);
  const pmt::pmt_t radio = pmt::dict_ref(meta, pmt::mp("radio"), pmt::PMT_NIL);
  const pmt::pmt_t start = pmt::dict_ref(meta, pmt::mp("start_sample"), pmt::from_long(0));
  if (!pmt::is_integer(radio) || !pmt::is_integer(start)) return malformed();
  const long sender = pmt::to_long(radio);
  const std::vector<gr_complex>& samples = pmt::c32vector_elements(pmt::cdr(message));
  if (sender < 0 || sender >= radios_ || samples.empty()) return malformed();
  schedule(static_cast<int>(sender), samples, pmt::to_long(start));
}

void channel_mixer_impl::schedule(int sender, std::vector<gr_complex> samples,
                                  std::int64_t start_sample) {
  check(sender >= 0 && sender < radios_ && !samples.empty(),
        "schedule: sender " + std::to_string(sender) + "; allowed: 0.." +
            std::to_string(radios_ - 1) + " with at least one sample");
  const auto length = static_cast<std::int64_t>(samples.size());
  const auto burst = std::make_shared<const std::vector<gr_complex>>(std::move(samples));
  const std::lock_guard lock(mutex_);
  const auto s = static_cast<std::size_t>(sender);
  // In real time a burst begins at the wall clock's sample: while every receiver is idle the
  // scheduler does not call the block, so produced_ stays where the last burst's samples
  // ended, and a burst placed there would close the idle gap before it (two bursts that
  // overlap on the wall clock would not overlap in the signal).
  const std::int64_t now_sample =
      realtime_ && started_ ? wall_sample(std::chrono::steady_clock::now()) : 0;
  // A radio sends one burst at a time: one that comes while the sender's previous burst is
  // still on the air follows it, as a radio's transmit queue would.
  const std::int64_t start = std::max({start_sample, produced_, now_sample, busy_until_[s]});
  busy_until_[s] = start + length;
  ++counts_.bursts;
  deaf_[s].emplace_back(start, start + length);
  std::uniform_real_distribution<float> turn(0.0F, 2.0F * std::numbers::pi_v<float>);
  for (int r = 0; r < radios_; ++r) {
    const std::size_t link = s * static_cast<std::size_t>(radios_) + static_cast<std::size_t>(r);
    const gr_complex phase = std::polar(1.0F, turn(phase_rng_));
    if (amplitude_[link] <= 0.0F) continue;
    const Arrival arrival{start + delay_[link], burst, amplitude_[link] * phase};
    auto& pending = pending_[static_cast<std::size_t>(r)];
    pending.insert(std::upper_bound(pending.begin(), pending.end(), arrival.start,
                                    [](std::int64_t k, const Arrival& a) { return k < a.start; }),
                   arrival);
    const Span gate{arrival.start - flush_, arrival.end() + flush_};
    auto& gates = gates_[static_cast<std::size_t>(r)];
    gates.insert(std::upper_bound(gates.begin(), gates.end(), gate), gate);
  }
}

std::int64_t channel_mixer_impl::wall_sample(std::chrono::steady_clock::time_point now) const {
  const std::chrono::duration<double> elapsed = now - *started_;
  return static_cast<std::int64_t>(elapsed.count() * sample_rate_hz_);
}

std::int64_t channel_mixer_impl::samples_allowed(std::int64_t wanted) {
  if (!realtime_) return wanted;
  const auto now = std::chrono::steady_clock::now();
  std::int64_t due;
  {
    const std::lock_guard lock(mutex_);
    if (!started_) started_ = now;
    due = wall_sample(now) - produced_;
  }
  if (due < chunk_) {
    std::this_thread::sleep_for(
        std::chrono::duration<double>(static_cast<double>(chunk_ - due) / sample_rate_hz_));
    due = chunk_;
  }
  return std::min(wanted, due);
}

std::vector<channel_mixer_impl::Span> channel_mixer_impl::take_spans(int r, std::int64_t first,
                                                                     std::int64_t end) {
  std::vector<Span> spans;
  std::vector<Span> kept;
  auto& gates = gates_[static_cast<std::size_t>(r)];
  auto gate = gates.begin();
  for (; gate != gates.end() && gate->first < end; ++gate) {
    if (gate->second > end) kept.push_back(*gate);
    const std::int64_t lo = std::max(gate->first, first);
    const std::int64_t hi = std::min(gate->second, end);
    if (lo >= hi) continue;
    if (!spans.empty() && lo <= spans.back().second)
      spans.back().second = std::max(spans.back().second, hi);
    else
      spans.emplace_back(lo, hi);
  }
  kept.insert(kept.end(), gate, gates.end());
  gates = std::move(kept);
  return spans;
}

void channel_mixer_impl::signal(int r, gr_complex* out, std::int64_t first,
                                std::int64_t end) const {
  const auto rr = static_cast<std::size_t>(r);
  std::fill(out, out + (end - first), gr_complex(0.0F, 0.0F));
  for (const Arrival& a : pending_[rr]) {
    if (a.start >= end) break;
    const std::int64_t lo = std::max(a.start, first);
    const std::int64_t hi = std::min(a.end(), end);
    const gr_complex* in = a.samples->data() + (lo - a.start);
    for (std::int64_t k = lo; k < hi; ++k) out[k - first] += a.gain * *in++;
  }
  for (const Span& d : deaf_[rr]) {
    const std::int64_t lo = std::max(d.first, first);
    const std::int64_t hi = std::min(d.second, end);
    if (lo < hi) std::fill(out + (lo - first), out + (hi - first), gr_complex(0.0F, 0.0F));
  }
  const float std = noise_std_[rr];
  if (std <= 0.0F) return;
  for (std::int64_t position = first; position < end;) {
    const std::int64_t index = position / kNoiseBlock;
    const std::int64_t stop = std::min(end, (index + 1) * kNoiseBlock);
    const std::uint64_t hash =
        mix64(noise_key_ ^ (static_cast<std::uint64_t>(r) << 40) ^ static_cast<std::uint64_t>(index));
    const std::int64_t offset =
        static_cast<std::int64_t>(hash % static_cast<std::uint64_t>(kNoiseTable - kNoiseBlock)) +
        (position - index * kNoiseBlock);
    const gr_complex* noise = noise_table_.data() + offset;
    for (std::int64_t k = position; k < stop; ++k) out[k - first] += std * *noise++;
    position = stop;
  }
}

int channel_mixer_impl::general_work(int noutput_items, gr_vector_int& /*ninput_items*/,
                                     gr_vector_const_void_star& /*input_items*/,
                                     gr_vector_void_star& output_items) {
  // In real time the samples before the first gate are handed to nobody: the count jumps over
  // them (an idle stretch costs one call), and at most noutput_items are handed from there on.
  std::int64_t n = noutput_items;
  if (realtime_) {
    const std::lock_guard lock(mutex_);
    std::int64_t gate_start = std::numeric_limits<std::int64_t>::max();
    for (const auto& gates : gates_) {
      if (!gates.empty()) gate_start = std::min(gate_start, gates.front().first);
    }
    n = gate_start == std::numeric_limits<std::int64_t>::max()
            ? std::numeric_limits<std::int64_t>::max() / 2
            : std::max<std::int64_t>(gate_start - produced_, 0) + noutput_items;
  }
  if (length_samples_ > 0) {
    std::int64_t left;
    {
      const std::lock_guard lock(mutex_);
      left = length_samples_ - produced_;
    }
    if (left <= 0) return WORK_DONE;
    n = std::min(n, left);
  }
  n = samples_allowed(n);
  const std::lock_guard lock(mutex_);
  const std::int64_t first = produced_;
  const std::int64_t end = first + n;
  std::int64_t handed_to_all = 0;
  for (int r = 0; r < radios_; ++r) {
    const auto rr = static_cast<std::size_t>(r);
    auto* out = static_cast<gr_complex*>(output_items[rr]);
    std::int64_t handed = 0;
    for (const auto& [lo, hi] : take_spans(r, first, end)) {
      signal(r, out + handed, lo, hi);
      handed += hi - lo;
    }
    produce(r, static_cast<int>(handed));
    handed_to_all += handed;
    counts_.delivered[rr] += handed;
    std::erase_if(pending_[rr], [end](const Arrival& a) { return a.end() <= end; });
    std::erase_if(deaf_[rr], [end](const Span& d) { return d.second <= end; });
  }
  produced_ = end;
  // The lag that matters is that of samples a receiver is handed: after an idle stretch, in
  // which the block is not called, the sample count catches up without handing anything.
  if (realtime_ && started_ && handed_to_all > 0) {
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - *started_;
    counts_.lag_s = elapsed.count() - static_cast<double>(end) / sample_rate_hz_;
    counts_.max_lag_s = std::max(counts_.max_lag_s, counts_.lag_s);
  }
  return WORK_CALLED_PRODUCE;
}

channel_mixer::Counts channel_mixer_impl::counts() const {
  const std::lock_guard lock(mutex_);
  Counts c = counts_;
  c.samples = produced_;
  return c;
}

}  // namespace gr::ncsmac
