// Hand-written pybind11 bindings of the ncsmac blocks (`from gnuradio import ncsmac`), so a
// header edit needs no regenerated bindings (gr_modtool's are hash-checked).
#include <gnuradio/ncsmac/channel_mixer.h>
#include <gnuradio/ncsmac/gateway_mac.h>
#include <gnuradio/ncsmac/node_mac.h>
#include <gnuradio/ncsmac/pdu_counter.h>
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;

PYBIND11_MODULE(ncsmac_python, m) {
  m.doc() = "ncsmac MAC blocks: the project's MAC machines as GNU Radio message blocks";
  // gr.block's and pmt's Python types must be registered before ours refer to them.
  py::module::import("pmt");
  py::module::import("gnuradio.gr");

  using gr::ncsmac::channel_mixer;
  using gr::ncsmac::gateway_mac;
  using gr::ncsmac::pdu_counter;
  using gr::ncsmac::node_mac;
  py::class_<node_mac, gr::block, gr::basic_block, std::shared_ptr<node_mac>>(m, "node_mac")
      .def(py::init(&node_mac::make), py::arg("protocol"), py::arg("options"),
           py::arg("loop_count"), py::arg("loop"), py::arg("sample_period_ms") = 10.0,
           py::arg("seed") = 1, py::arg("repetition") = 0, py::arg("epoch_steady_ns") = 0,
           py::arg("stats_period_s") = 0.0, "A loop's node MAC machine (docs/radios.md).")
      .def("stats", &node_mac::stats, "The stats dictionary (a pmt dict).");
  py::class_<gateway_mac, gr::block, gr::basic_block, std::shared_ptr<gateway_mac>>(m,
                                                                                    "gateway_mac")
      .def(py::init(&gateway_mac::make), py::arg("protocol"), py::arg("options"),
           py::arg("loop_count"), py::arg("loop_classes"), py::arg("sample_period_ms") = 10.0,
           py::arg("seed") = 1, py::arg("repetition") = 0, py::arg("epoch_steady_ns") = 0,
           py::arg("stats_period_s") = 0.0, "The gateway MAC machine (docs/radios.md).")
      .def("stats", &gateway_mac::stats, "The stats dictionary (a pmt dict).");
  // channel_mixer.py checks and broadcasts the parameters and makes the block with this.
  py::class_<channel_mixer, gr::block, gr::basic_block, std::shared_ptr<channel_mixer>>(
      m, "channel_mixer_block")
      .def(
          "schedule",
          [](channel_mixer& self, int sender,
             const py::array_t<gr_complex, py::array::c_style | py::array::forcecast>& samples,
             std::int64_t start_sample) {
            self.schedule(sender, std::vector<gr_complex>(samples.data(),
                                                          samples.data() + samples.size()),
                          start_sample);
          },
          py::arg("sender"), py::arg("samples"), py::arg("start_sample") = 0,
          "Puts one burst of `sender` on the air from max(start_sample, the next sample).")
      .def(
          "counts",
          [](const channel_mixer& self) {
            const channel_mixer::Counts c = self.counts();
            py::dict d;
            d["bursts"] = c.bursts;
            d["malformed"] = c.malformed;
            d["samples"] = c.samples;
            d["delivered"] = c.delivered;
            d["lag_s"] = c.lag_s;
            d["max_lag_s"] = c.max_lag_s;
            return d;
          },
          "Bursts taken, malformed messages dropped, samples of air made, samples handed to "
          "each receiver, and in real time the lag behind the wall clock (s) now and at most.");
  m.def("make_channel_mixer", &channel_mixer::make, py::arg("radio_count"), py::arg("gain_db"),
        py::arg("delay_samples"), py::arg("noise_amplitude"), py::arg("seed"),
        py::arg("sample_rate_hz"), py::arg("realtime"), py::arg("length_samples"),
        py::arg("chunk_s"), py::arg("flush_samples"));
  py::class_<pdu_counter, gr::block, gr::basic_block, std::shared_ptr<pdu_counter>>(
      m, "pdu_counter")
      .def(py::init(&pdu_counter::make), py::arg("ports"),
           "Counts the messages on each input port named in `ports`.")
      .def("count", &pdu_counter::count, py::arg("port"), "Messages that reached `port`.");
}
