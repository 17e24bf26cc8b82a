// Output-directory helpers shared by the subcommands.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace swarmplan::apps {

/// Creates DIR (and parents); throws std::runtime_error naming it on failure.
void makeOutputDir(const std::string& dir);
/// Writes pretty JSON to DIR/name atomically (AtomicFile); throws IoError on failure.
void writeJson(const std::string& dir, const std::string& name, const nlohmann::json& j);
/// Metadata recorded with every result: command, scenario file, seeds, git commit, UTC time.
nlohmann::json runInfo(const std::string& command, const std::string& scenario_file);

}  // namespace swarmplan::apps
