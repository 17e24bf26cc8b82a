// Subcommands of the swarmplan CLI. Each registers its options on the app and returns the
// callback that runs it. Exit codes: 0 success, 1 runtime failure, 2 bad input (config, flags).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace swarmplan::apps {

using Command = std::function<int()>;

Command addMapCommand(CLI::App& app);
Command addSimCommand(CLI::App& app);
Command addPlanCommand(CLI::App& app);
Command addBenchCommand(CLI::App& app);
Command addAgentCommand(CLI::App& app);
Command addLaunchCommand(CLI::App& app);
Command addViewCommand(CLI::App& app);
Command addExportCommand(CLI::App& app);

}  // namespace swarmplan::apps
