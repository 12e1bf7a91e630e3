// channel_mixer: the virtual air at sample level (docs/radios.md, "Channel mixer").
//   bursts      in: complex PDUs of one burst each, metadata {radio: sender, start_sample: k}
//   out 0..R-1  one complex stream per radio (0 = gateway, i = node i): what it receives
// Each burst reaches every other radio with the link's gain, delay and a random carrier phase
// per burst and link; overlapping bursts add sample by sample, then the receiver's noise, so
// collisions and capture happen in the signal. A transmitting radio hears nothing (half
// duplex). A receiver is handed only the samples within flush_samples of a burst that reaches
// it, so an idle receiver (and an idle transmitter) costs nothing. Malformed messages are
// counted and dropped.
#pragma once

#include <gnuradio/block.h>
#include <gnuradio/gr_complex.h>
#include <gnuradio/ncsmac/api.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace gr::ncsmac {

class NCSMAC_API channel_mixer : virtual public gr::block {
 public:
  using sptr = std::shared_ptr<channel_mixer>;

  struct Counts {
    std::uint64_t bursts = 0;     // bursts taken
    std::uint64_t malformed = 0;  // messages dropped
    std::int64_t samples = 0;     // samples of air made: the mixer's time
    std::vector<std::int64_t> delivered;  // samples handed to each receiver
    double lag_s = 0.0;           // in real time: how far the air lags the wall clock now
    double max_lag_s = 0.0;       // and at most
  };

  // gain_db and delay_samples: radio_count² values, row-major [sender][receiver] (a gain of
  // -inf: the link does not exist); noise_amplitude: the noise's standard deviation per
  // complex sample, one per radio; realtime: no faster than the wall clock, in steps of
  // chunk_s; length_samples > 0 ends the stream there. std::invalid_argument naming the
  // parameter for bad values.
  static sptr make(int radio_count, const std::vector<double>& gain_db,
                   const std::vector<std::int64_t>& delay_samples,
                   const std::vector<double>& noise_amplitude, std::uint64_t seed,
                   double sample_rate_hz, bool realtime, std::int64_t length_samples,
                   double chunk_s, int flush_samples);

  // Puts one burst of `sender` on the air from max(start_sample, the next sample, the end of
  // the sender's previous burst): what a burst PDU does, callable from another thread.
  virtual void schedule(int sender, std::vector<gr_complex> samples,
                        std::int64_t start_sample) = 0;
  virtual Counts counts() const = 0;
};

}  // namespace gr::ncsmac
