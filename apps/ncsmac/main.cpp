// ncsmac: the command line. Subcommands live one per file beside this one.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <iostream>

#include "bound_command.hpp"
#include "command_exit.hpp"
#include "inspect_command.hpp"
#include "protocols_command.hpp"
#include "report_command.hpp"
#include "run_command.hpp"
#include "task_distribution.hpp"
#include "testbed_commands.hpp"
#include "ncsmac/core/config_error.hpp"
#include "ncsmac/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ncsmac: task-oriented MAC scheduling for networked control systems"};
  app.set_version_flag("--version", std::string(ncsmac::kVersionAndRevision));
  app.require_subcommand(1);
  ncsmac::cli::add_inspect_command(app);
  ncsmac::cli::add_run_command(app);
  ncsmac::cli::add_report_command(app);
  ncsmac::cli::add_protocols_command(app);
  ncsmac::cli::add_bound_command(app);
  ncsmac::cli::add_testbed_command(app);
  ncsmac::cli::add_plant_command(app);
  ncsmac::cli::add_controller_command(app);
  ncsmac::cli::add_radio_command(app);
  ncsmac::cli::add_gateway_command(app);
  ncsmac::cli::add_air_command(app);
  int status = 0;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    status = app.exit(e);
  } catch (const ncsmac::cli::CommandExit& e) {
    std::cerr << e.message << '\n';
    status = e.code;
  } catch (const ncsmac::ConfigError& e) {
    std::cerr << "error: " << e.what() << '\n';
    status = 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    status = 1;
  }
  // A run spread over MPI ranks (task_distribution.hpp) ends MPI here.
  return ncsmac::cli::end_task_distribution(status);
}
