// Subcommands of the swarmplan CLI. Each registers its options on the app and returns the
// callback that runs it. Exit codes: 0 success, 1 runtime failure, 2 bad input (config, flags).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <functional>
#include <string>

namespace swarmplan::apps {

using Command = std::function<int()>;

/// A number in [lo, hi] that is finite: CLI::Range alone lets "nan" through (every comparison with
/// NaN is false). Every numeric flag of the CLI uses it.
inline CLI::Validator FiniteRange(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0.0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return "'" + text + "' is not a number";
        } catch (const std::exception&) {
          return "'" + text + "' is not a number";
        }
        if (!std::isfinite(v) || v < lo || v > hi) {
          return "'" + text + "' is not a finite number in [" + CLI::detail::to_string(lo) + ", " +
                 CLI::detail::to_string(hi) + "]";
        }
        return {};
      },
      "FINITE in [" + CLI::detail::to_string(lo) + " - " + CLI::detail::to_string(hi) + "]");
}

/// A seed: a non-negative integer written with digits only ("-1" would wrap to 2^64 - 1).
inline CLI::Validator SeedDigits() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
          return "'" + text + "' is not a non-negative integer seed";
        }
        return {};
      },
      "SEED (0 .. 2^64-1)");
}

Command addMapCommand(CLI::App& app);
Command addSimCommand(CLI::App& app);
Command addPlanCommand(CLI::App& app);
Command addBenchCommand(CLI::App& app);
Command addAgentCommand(CLI::App& app);
Command addLaunchCommand(CLI::App& app);
Command addViewCommand(CLI::App& app);
Command addExportCommand(CLI::App& app);
Command addSecurityCommand(CLI::App& app);
Command addParamsCommand(CLI::App& app);

}  // namespace swarmplan::apps
