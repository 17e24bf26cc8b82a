// swarmplan params: the scenario parameter reference, generated from the parameter tables
// (docs/parameters.md is this command's --markdown output).
#include <iostream>
#include <memory>

#include "commands.h"
#include "swarmplan/config/parameters.h"

namespace swarmplan::apps {

Command addParamsCommand(CLI::App& app) {
  auto markdown = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "params", "Print the scenario parameters (key, default, allowed, unit, description)");
  cmd->add_flag("--markdown", *markdown, "As Markdown (docs/parameters.md)");
  return [markdown]() {
    std::cout << (*markdown ? config::parametersMarkdown() : config::parametersYaml());
    return 0;
  };
}

}  // namespace swarmplan::apps
