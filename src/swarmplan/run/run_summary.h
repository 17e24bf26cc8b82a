// The parts of summary.json that `swarmplan sim` and the DDS launcher (`swarmplan launch`) share:
// the flight metrics, the run identity, and the metrics recomputed from a written run directory.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarmplan/analysis/flight_metrics.h"
#include "swarmplan/config/scenario.h"

namespace swarmplan::run {

/// The flight metrics as summary.json reports them.
nlohmann::json metricsJson(const analysis::SwarmMetrics& m);

/// The run-identity part of summary.json (scenario, mode, seeds, network, δ_DC, t_max, compute
/// model, git commit, drone count) and the replan compute-time quantiles, added to `summary`.
void addRunHeader(nlohmann::json& summary, const config::Scenario& s,
                  const std::string& compute_model, const std::vector<double>& compute_ms);

/// Recomputes the flight metrics from a run directory's states.csv and map.json with the
/// scenario's goals and radius: the same figures summary.json reports, from the written states.
nlohmann::json recomputeFromStates(const std::string& run_dir, const config::Scenario& s);

}  // namespace swarmplan::run
