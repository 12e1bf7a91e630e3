// Hand-written pybind11 bindings of the ncsmac blocks (`from gnuradio import ncsmac`), so a
// header edit needs no regenerated bindings (gr_modtool's are hash-checked).
#include <gnuradio/ncsmac/gateway_mac.h>
#include <gnuradio/ncsmac/node_mac.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;

PYBIND11_MODULE(ncsmac_python, m) {
  m.doc() = "ncsmac MAC blocks: the project's MAC machines as GNU Radio message blocks";
  // gr.block's and pmt's Python types must be registered before ours refer to them.
  py::module::import("pmt");
  py::module::import("gnuradio.gr");

  using gr::ncsmac::gateway_mac;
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
}
