// Names of the statuses and verdicts, and the PlanStatus derived from the verdicts.
#include "swarmplan/planner/plan_types.h"

#include <algorithm>

namespace swarmplan::planner {

// The names are the tables in plan_types.h; string literals, so data() is null-terminated.
const char* toString(PlanStatus status) { return enumName(status).data(); }

const char* toString(CandidateVerdict verdict) { return enumName(verdict).data(); }

bool CandidateOutcome::optimized() const {
  switch (verdict) {
    case CandidateVerdict::kPrunedByPeers:
    case CandidateVerdict::kSkippedEnoughFeasible:
    case CandidateVerdict::kSkippedBudget:
    case CandidateVerdict::kPathTooShort:
      return false;
    case CandidateVerdict::kFeasible:
    case CandidateVerdict::kOptimizerFailed:
    case CandidateVerdict::kLimits:
    case CandidateVerdict::kObstacle:
    case CandidateVerdict::kPeer:
      return true;
  }
  return false;
}

PlanStatus failureStatus(std::span<const CandidateVerdict> verdicts) {
  const auto any = [&](CandidateVerdict v) {
    return std::find(verdicts.begin(), verdicts.end(), v) != verdicts.end();
  };
  if (any(CandidateVerdict::kPeer)) return PlanStatus::kCollidesWithPeer;
  if (any(CandidateVerdict::kObstacle)) return PlanStatus::kCollidesWithObstacle;
  return PlanStatus::kOptimizationFailed;
}

PlanStatus planStatus(std::span<const CandidateVerdict> verdicts) {
  const bool feasible =
      std::find(verdicts.begin(), verdicts.end(), CandidateVerdict::kFeasible) != verdicts.end();
  return feasible ? PlanStatus::kSuccess : failureStatus(verdicts);
}

std::vector<CandidateVerdict> verdicts(const PlanResult& result) {
  std::vector<CandidateVerdict> v;
  v.reserve(result.candidates.size());
  for (const CandidateOutcome& c : result.candidates) v.push_back(c.verdict);
  return v;
}

std::array<int, kVerdictCount> verdictCounts(const PlanResult& result) {
  std::array<int, kVerdictCount> counts{};
  for (const CandidateOutcome& c : result.candidates) ++counts[static_cast<std::size_t>(c.verdict)];
  return counts;
}

}  // namespace swarmplan::planner
