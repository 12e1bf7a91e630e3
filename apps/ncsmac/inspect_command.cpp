#include "inspect_command.hpp"

#include <fmt/format.h>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "ncsmac/control/error_model.hpp"
#include "ncsmac/control/lqr.hpp"
#include "ncsmac/core/config_error.hpp"
#include "ncsmac/scenario/scenario_file.hpp"

namespace ncsmac::cli {
namespace {

struct InspectOptions {
  std::string file;
  bool json = false;
  int max_age = 20;
};

nlohmann::json matrix_json(const Matrix& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

// A finite number, or the string "inf" (JSON has no infinity).
nlohmann::json number_json(double value) {
  if (std::isfinite(value)) return value;
  return value > 0 ? "inf" : (value < 0 ? "-inf" : "nan");
}

std::string matrix_text(const std::string& label, const Matrix& m) {
  std::string text;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    text += fmt::format("  {:<6}", r == 0 ? label : "");
    for (Eigen::Index c = 0; c < m.cols(); ++c) text += fmt::format(" {:>13.6g}", m(r, c));
    text += '\n';
  }
  return text;
}

void run_inspect(const InspectOptions& options) {
  const ScenarioFile scenario = load_scenario_file(options.file);
  nlohmann::json classes = nlohmann::json::array();
  std::string text;
  if (!scenario.name.empty()) text += fmt::format("scenario {}: {}\n", scenario.name, scenario.description);
  for (const LoopClass& loop : scenario.loop_classes) {
    const LtiSystem& s = loop.system;
    LqrDesign design;
    try {
      design = design_lqr(s);
    } catch (const ModelError& e) {
      throw ConfigError(scenario.file, "loop_class." + loop.name, e.what());
    }
    const ErrorModel errors(s.A(), s.sigma(), design.control_cost_weight);
    // tr(PΣ): the mean LQG stage cost with the true state, which the control cost adds to.
    const double full_information_cost = (design.P * s.sigma()).trace();
    nlohmann::json mse = nlohmann::json::array();
    nlohmann::json nmse = nlohmann::json::array();
    nlohmann::json control_cost = nlohmann::json::array();
    for (int age = 1; age <= options.max_age; ++age) {
      mse.push_back(number_json(errors.mse(age)));
      nmse.push_back(number_json(errors.nmse(age)));
      control_cost.push_back(number_json(errors.control_cost(age)));
    }
    classes.push_back({{"name", loop.name},
                       {"description", loop.description},
                       {"state_dim", s.state_dim()},
                       {"input_dim", s.input_dim()},
                       {"A", matrix_json(s.A())},
                       {"B", matrix_json(s.B())},
                       {"sigma", matrix_json(s.sigma())},
                       {"Q", matrix_json(s.Q())},
                       {"R", matrix_json(s.R())},
                       {"P", matrix_json(design.P)},
                       {"L", matrix_json(design.L)},
                       {"control_cost_weight", matrix_json(design.control_cost_weight)},
                       {"full_information_cost", full_information_cost},
                       {"open_loop_spectral_radius", design.open_loop_spectral_radius},
                       {"closed_loop_spectral_radius", design.closed_loop_spectral_radius},
                       {"riccati_relative_residual", design.riccati_relative_residual},
                       {"riccati_method", name(design.riccati_method)},
                       {"riccati_iterations", design.riccati_iterations},
                       {"mse", mse},
                       {"nmse", nmse},
                       {"control_cost", control_cost}});
    text += fmt::format("\nloop class {} ({}x{}): {}\n", loop.name, s.state_dim(), s.input_dim(),
                        loop.description);
    text += matrix_text("A", s.A()) + matrix_text("B", s.B()) + matrix_text("Sigma", s.sigma()) +
            matrix_text("Q", s.Q()) + matrix_text("R", s.R()) + matrix_text("P", design.P) +
            matrix_text("L", design.L) + matrix_text("M", design.control_cost_weight);
    text += fmt::format(
        "  spectral radius: open loop {:.6g}, closed loop A-BL {:.6g}; Riccati: {}, {} {}, "
        "relative residual {:.1e}\n",
        design.open_loop_spectral_radius, design.closed_loop_spectral_radius,
        name(design.riccati_method), design.riccati_iterations,
        design.riccati_method == RiccatiMethod::doubling ? "steps" : "Newton steps after it",
        design.riccati_relative_residual);
    text += fmt::format(
        "  LQG cost with the true state tr(P Sigma) {:.6g}; an estimate of age AoI adds the "
        "control cost tr(M Sigma(AoI)), M = L^T (B^T P B + R) L\n",
        full_information_cost);
    text += fmt::format("  {:>5} {:>14} {:>14} {:>14}\n", "AoI", "MSE", "nMSE", "control cost");
    for (int age = 1; age <= options.max_age; ++age) {
      text += fmt::format("  {:>5} {:>14.6g} {:>14.6g} {:>14.6g}\n", age, errors.mse(age),
                          errors.nmse(age), errors.control_cost(age));
    }
  }
  if (options.json) {
    const nlohmann::json document = {{"file", scenario.file},
                                     {"scenario", scenario.name},
                                     {"description", scenario.description},
                                     {"loop_classes", classes}};
    std::cout << document.dump(2) << '\n';
  } else {
    std::cout << text;
  }
}

}  // namespace

void add_inspect_command(CLI::App& app) {
  auto options = std::make_shared<InspectOptions>();
  CLI::App* inspect = app.add_subcommand(
      "inspect",
      "Print each loop class's matrices, LQR design and MSE/nMSE/control cost against AoI");
  inspect->add_option("file", options->file, "Scenario file (TOML)")->required();
  inspect->add_flag("--json", options->json, "Print JSON instead of text");
  inspect->add_option("--max-age", options->max_age, "Largest AoI in the error tables")
      ->check(CLI::Range(1, 100000));
  inspect->callback([options] { run_inspect(*options); });
}

}  // namespace ncsmac::cli
