// The channel_mixer block (include/gnuradio/ncsmac/channel_mixer.h).
#pragma once

#include <gnuradio/ncsmac/channel_mixer.h>

#include <chrono>
#include <mutex>
#include <optional>
#include <random>
#include <utility>

namespace gr::ncsmac {

class channel_mixer_impl : public channel_mixer {
 public:
  channel_mixer_impl(int radio_count, const std::vector<double>& gain_db,
                     const std::vector<std::int64_t>& delay_samples,
                     const std::vector<double>& noise_amplitude, std::uint64_t seed,
                     double sample_rate_hz, bool realtime, std::int64_t length_samples,
                     double chunk_s, int flush_samples);

  void schedule(int sender, std::vector<gr_complex> samples, std::int64_t start_sample) override;
  Counts counts() const override;

  int general_work(int noutput_items, gr_vector_int& ninput_items,
                   gr_vector_const_void_star& input_items,
                   gr_vector_void_star& output_items) override;

 private:
  // One burst as one receiver gets it: from `start` (its sample index there), scaled by the
  // link's gain and this burst's carrier phase.
  struct Arrival {
    std::int64_t start;
    std::shared_ptr<const std::vector<gr_complex>> samples;
    gr_complex gain;
    std::int64_t end() const { return start + static_cast<std::int64_t>(samples->size()); }
  };
  using Span = std::pair<std::int64_t, std::int64_t>;  // [first, end) in samples

  void handle_burst(const pmt::pmt_t& message);
  // How many samples the wall clock allows now (sleeps until a chunk is due); all of
  // `wanted` when not in real time.
  std::int64_t samples_allowed(std::int64_t wanted);
  // The wall clock's sample at `now`, counted from the first work call (started_ set; the
  // caller holds mutex_).
  std::int64_t wall_sample(std::chrono::steady_clock::time_point now) const;
  // The parts of [first, end) receiver r is handed, merged and in order; drops the gates that
  // end within it.
  std::vector<Span> take_spans(int r, std::int64_t first, std::int64_t end);
  // Receiver r's antenna over [first, end) into out: the bursts that reach it, nothing while
  // it transmits, then its noise.
  void signal(int r, gr_complex* out, std::int64_t first, std::int64_t end) const;

  const int radios_;
  std::vector<float> amplitude_;  // [sender * radios_ + receiver]; 0: no link
  std::vector<std::int64_t> delay_;
  std::vector<float> noise_std_;  // per receiver, of the complex sample (I and Q: / √2 each)
  std::vector<gr_complex> noise_table_;
  std::uint64_t noise_key_;
  const double sample_rate_hz_;
  const bool realtime_;
  const std::int64_t length_samples_;
  const std::int64_t chunk_;
  const std::int64_t flush_;

  mutable std::mutex mutex_;
  std::mt19937_64 phase_rng_;
  std::int64_t produced_ = 0;
  std::vector<std::vector<Arrival>> pending_;  // per receiver, sorted by start
  std::vector<std::vector<Span>> gates_;       // per receiver, sorted by first
  std::vector<std::vector<Span>> deaf_;        // per radio: while it transmits
  std::vector<std::int64_t> busy_until_;
  Counts counts_;
  std::optional<std::chrono::steady_clock::time_point> started_;
};

}  // namespace gr::ncsmac
