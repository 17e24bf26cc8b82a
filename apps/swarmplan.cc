#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"swarmplan: decentralized drone swarm planner under communication delay"};
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
