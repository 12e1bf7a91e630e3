#include "ncsmac/experiment/point_record.hpp"

#include <algorithm>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/mac/protocol_factory.hpp"
#include "ncsmac/theory/aoi_formulas.hpp"

namespace ncsmac::experiment {
store::PointRecord point_record(const SweepPoint& point, const RunScenario& scenario) {
  store::PointRecord record;
  record.point_id = point.index;
  record.label = point.label;
  for (const SweepParameter& p : point.parameters) record.parameters.emplace_back(p.key, p.value_label);
  record.protocol = scenario.protocol.name;
  record.metric = mac::name(scenario.protocol.metric);
  record.preset = scenario.medium_preset;
  record.loops = scenario.simulation.loops.size();
  record.repetitions = scenario.repetitions;
  record.divergence_threshold = scenario.simulation.divergence_threshold;

  for (const sim::LoopSetup& loop : scenario.simulation.loops) {
    if (std::any_of(record.classes.begin(), record.classes.end(),
                    [&](const store::LoopClassRecord& c) { return c.name == loop.class_name; })) {
      continue;
    }
    store::LoopClassRecord c;
    c.name = loop.class_name;
    c.state_dimension = static_cast<std::size_t>(loop.system.state_dim());
    c.input_dimension = static_cast<std::size_t>(loop.system.input_dim());
    c.spectral_radius = loop.design.open_loop_spectral_radius;
    const ErrorModel model(loop.system.A(), loop.system.sigma());
    c.noise_trace = model.noise_trace();
    for (Step age = 1; age <= kErrorModelAges; ++age) {
      c.mse.push_back(model.mse(age));
      c.nmse.push_back(model.nmse(age));
    }
    record.classes.push_back(std::move(c));
  }

  // The parameters the machines run with, defaults decided (SA's p, ADRA's (δ, p)).
  const mac::ProtocolFactory factory(
      scenario.protocol, mac::MacNetwork{record.loops, scenario.simulation.sample_period});
  const mac::ProtocolSpec& spec = factory.spec();
  const mac::ProtocolInfo& protocol = factory.protocol();
  const int n = static_cast<int>(record.loops);
  record.theory.emplace_back("sa_optimal_mean_aoi",
                             theory::slotted_aloha_mean_aoi(n, theory::slotted_aloha_optimal_p(n)));
  if (protocol.mechanism == mac::Mechanism::slotted_aloha) {
    const double p = *spec.access_probability;
    record.theory.emplace_back("mean_aoi", theory::slotted_aloha_mean_aoi(n, p));
    record.theory.emplace_back("access_probability", p);
  } else if (protocol.mechanism == mac::Mechanism::adra) {
    // The nodes compare Δ̂ = s + 1 − ν_ack with δ; the formula's δ applies to s − ν_ack.
    const int theory_delta = std::max(1, *spec.age_threshold - 1);
    record.theory.emplace_back("mean_aoi", theory::adra_mean_aoi(n, theory_delta, *spec.access_probability));
    record.theory.emplace_back("access_probability", *spec.access_probability);
    record.theory.emplace_back("age_threshold", *spec.age_threshold);
    record.theory.emplace_back("age_threshold_theory", theory_delta);
  } else if (protocol.mechanism == mac::Mechanism::beacon_schedule &&
             protocol.policy == "round_robin") {
    record.theory.emplace_back("mean_aoi", theory::round_robin_mean_aoi(n));
  }
  return record;
}

}  // namespace ncsmac::experiment
