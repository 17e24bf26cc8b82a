#include "swarmplan/planner/solve_schedule.h"

#include <fmt/format.h>

#include <algorithm>
#include <span>

namespace swarmplan::planner {
namespace {

/// One group (a solve step and its retime steps) run to its CHECK.
CandidateOutcome runGroup(const SolveSchedule& s, const SolveCallbacks& cb, double mu,
                          std::span<const SolveStep> retimes, int budget) {
  CandidateOutcome c;
  c.verdict = CandidateVerdict::kPathTooShort;  // until the optimizer runs
  double speed = s.nominal_speed_mps;
  for (std::size_t attempt = 0; attempt <= retimes.size(); ++attempt) {
    if (attempt > 0 && c.evaluations >= budget) {
      c.note += "; no slower retry: evaluation budget of the replan spent";
      break;
    }
    SolveAttempt a = cb.solve(mu, speed);
    if (a.too_short) {
      c.note = "path too short to optimize";
      break;
    }
    c.verdict = CandidateVerdict::kOptimizerFailed;  // until the CHECK says otherwise
    c.cost = a.cost;
    c.trajectory = std::move(a.trajectory);
    c.evaluations += a.evaluations;
    c.note = std::move(a.note);
    if (attempt == retimes.size()) break;
    // Too fast for the next retime step: infeasible, or (kSlower) usable but over the CHECK's
    // limits; the limits test runs only when it decides.
    const bool on_limits = retimes[attempt] == SolveStep::kSlower;
    const bool too_fast =
        a.infeasible || (on_limits && a.usable && !cb.within_limits(c.trajectory));
    if (!too_fast) break;
    speed *= s.retime_factor;
  }
  if (c.verdict == CandidateVerdict::kOptimizerFailed && !c.trajectory.empty()) {
    CheckVerdict checked = cb.check(c.trajectory);
    c.verdict = checked.verdict;
    c.note += checked.note;
  }
  return c;
}

}  // namespace

double stepMu(SolveStep step, double mu, bool meets_peer) {
  switch (step) {
    case SolveStep::kAuto:
      return meets_peer ? mu : 0.0;
    case SolveStep::kAutoSwapped:
      return meets_peer ? 0.0 : mu;
    case SolveStep::kSmooth:
      return mu;
    default:
      return 0.0;
  }
}

CandidateOutcome runSolveSchedule(const SolveSchedule& s, const SolveCallbacks& cb) {
  CandidateOutcome c;
  std::vector<double> mus_run;
  std::size_t i = 0;
  while (i < s.steps.size()) {
    const SolveStep solve = s.steps[i];
    std::size_t end = i + 1;
    while (end < s.steps.size() && isRetime(s.steps[end])) ++end;
    const std::span<const SolveStep> retimes(s.steps.data() + i + 1, end - i - 1);
    i = end;
    const double mu = stepMu(solve, s.mu, s.meets_peer);
    if (mus_run.empty()) {
      c = runGroup(s, cb, mu, retimes, s.evaluation_budget);
      mus_run.push_back(mu);
      continue;
    }
    // A later solve: only for a rejected result, with evaluations left, in a metric not run yet
    // (the solve is deterministic: the same metric would give the same result).
    if (c.feasible() || c.verdict == CandidateVerdict::kPathTooShort ||
        c.evaluations >= s.evaluation_budget ||
        std::find(mus_run.begin(), mus_run.end(), mu) != mus_run.end()) {
      continue;
    }
    CandidateOutcome again = runGroup(s, cb, mu, retimes, s.evaluation_budget - c.evaluations);
    mus_run.push_back(mu);
    again.evaluations += c.evaluations;
    again.note =
        fmt::format("{} | {}: {}", c.note, mu > 0.0 ? "in J_s's metric" : "plain", again.note);
    c = std::move(again);
  }
  return c;
}

}  // namespace swarmplan::planner
