#include "python_policy.hpp"

#include <pybind11/numpy.h>

#include <stdexcept>
#include <utility>
#include <vector>

#include "ncsmac/control/error_model.hpp"

namespace py = pybind11;

namespace ncsmac::python {
namespace {

class PythonPolicy final : public mac::SchedulingPolicy {
 public:
  PythonPolicy(std::shared_ptr<py::object> function, std::string name)
      : function_(std::move(function)), name_(std::move(name)) {}

  std::string_view name() const override { return name_; }
  bool needs_error_models() const override { return true; }

  mac::LoopId select(TimeNs now, std::uint64_t grant, std::span<const mac::LoopView> loops) override {
    if (loops.empty()) return mac::no_loop;
    py::gil_scoped_acquire locked;
    const auto n = static_cast<py::ssize_t>(loops.size());
    py::array_t<std::int64_t> ids(n), ages(n);
    py::array_t<double> reliability(n), mse(n), nmse(n), control_cost(n);
    for (py::ssize_t i = 0; i < n; ++i) {
      const mac::LoopView& view = loops[static_cast<std::size_t>(i)];
      ids.mutable_at(i) = view.loop;
      ages.mutable_at(i) = view.estimated_age;
      reliability.mutable_at(i) = view.reliability;
      const ErrorModel& model = *view.error_model;
      mse.mutable_at(i) = model.mse(view.estimated_age);
      nmse.mutable_at(i) = model.nmse(view.estimated_age);
      control_cost.mutable_at(i) =
          model.has_control_cost() ? model.control_cost(view.estimated_age) : std::nan("");
    }
    py::dict views;
    views["loop"] = ids;
    views["age"] = ages;
    views["reliability"] = reliability;
    views["mse"] = mse;
    views["nmse"] = nmse;
    views["control_cost"] = control_cost;
    views["time_s"] = static_cast<double>(now) * 1e-9;
    views["grant"] = grant;
    py::object chosen;
    try {
      chosen = (*function_)(views);
    } catch (py::error_already_set& e) {
      throw std::runtime_error("ncsmac: the scheduling policy " + name_ + " raised " + e.what());
    }
    long long loop = -1;
    if (py::isinstance<py::int_>(chosen) || py::hasattr(chosen, "__index__")) {
      loop = py::int_(chosen).cast<long long>();
    }
    for (const mac::LoopView& view : loops) {
      if (view.loop == loop) return view.loop;
    }
    throw std::runtime_error("ncsmac: the scheduling policy " + name_ + " returned " +
                             py::repr(chosen).cast<std::string>() +
                             "; it must return one of views[\"loop\"] (1.." +
                             std::to_string(loops.size()) + ")");
  }

 private:
  std::shared_ptr<py::object> function_;
  std::string name_;
};

}  // namespace

mac::PolicyMaker python_policy_maker(py::object function, std::string name) {
  // The object is released with the GIL held, whichever thread drops the last maker.
  auto shared = std::shared_ptr<py::object>(new py::object(std::move(function)), [](py::object* o) {
    py::gil_scoped_acquire locked;
    delete o;
  });
  return [shared, name = std::move(name)] { return std::make_unique<PythonPolicy>(shared, name); };
}

}  // namespace ncsmac::python
