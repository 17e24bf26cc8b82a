// swarmplan command-line tool: one executable, one subcommand per task.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <exception>
#include <new>
#include <vector>

#include "commands.h"
#include "swarmplan/common/check.h"
#include "swarmplan/config/config_error.h"
#include "swarmplan/config/input_limits.h"

int main(int argc, char** argv) {
  CLI::App app{
      "swarmplan: decentralized, asynchronous trajectory planning for drone swarms that stays "
      "safe under communication delay (topological front end, B-spline back end, Delay Check "
      "with the CDD set).\nRun 'swarmplan SUBCOMMAND --help' for the options of each."};
  app.require_subcommand(1);
  // Accepted before or after the subcommand (fallthrough); launch passes it on to its agents.
  app.fallthrough();
  double max_input_mb = 0.0;
  app.add_option("--max-input-mb", max_input_mb,
                 fmt::format("Largest scenario or suite file read, in MiB (default {}), "
                             "checked before parsing; the YAML node cap follows (one node per "
                             "40 bytes)",
                             swarmplan::config::InputLimits{}.max_bytes >> 20))
      ->check(swarmplan::apps::FiniteRange(1.0, 65536.0));
  std::vector<swarmplan::apps::Command> commands;
  commands.push_back(swarmplan::apps::addMapCommand(app));
  commands.push_back(swarmplan::apps::addPlanCommand(app));
  commands.push_back(swarmplan::apps::addSimCommand(app));
  commands.push_back(swarmplan::apps::addBenchCommand(app));
  commands.push_back(swarmplan::apps::addAgentCommand(app));
  commands.push_back(swarmplan::apps::addLaunchCommand(app));
  commands.push_back(swarmplan::apps::addViewCommand(app));
  commands.push_back(swarmplan::apps::addExportCommand(app));
  commands.push_back(swarmplan::apps::addSecurityCommand(app));
  commands.push_back(swarmplan::apps::addParamsCommand(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (max_input_mb > 0.0) {
    swarmplan::config::inputLimits() = swarmplan::config::InputLimits::forMaxBytes(
        static_cast<std::uint64_t>(max_input_mb * 1024.0 * 1024.0));
  }
  try {
    for (auto& run : commands) {
      const int rc = run();
      if (rc >= 0) return rc;
    }
  } catch (const swarmplan::config::ConfigError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::bad_alloc& e) {  // a loader names the file; elsewhere this is all we know
    fmt::print(stderr, "error: out of memory ({})\n", e.what());
    return 1;
  } catch (const swarmplan::UsageError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
