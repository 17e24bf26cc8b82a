// The liveness pipeline of one replan (docs/design.md, "Liveness"): where a plan aims, where its
// candidate paths come from, and the schedule of solves each candidate gets. Each is an ordered
// list (scenario keys planner.aim, planner.candidates, planner.solve); an ablation removes an
// item, and a profile names a whole pipeline (planner.profile: default | paper).
//
//   aim:        give_way -> guide -> yield_rest_points -> pin_goal      (each one refines the aim)
//   candidates: straight -> topo -> committed_way -> peer_detours -> waiting
//   solve:      a solve, then `slower` re-timings, then the next solve when the CHECK rejects
#pragma once

#include <string>
#include <vector>

#include "swarmplan/common/enum_names.h"

namespace swarmplan::planner {

/// Where a plan aims, in the order the rules apply.
enum class AimRule {
  kGiveWay,          ///< the Agent aims aside for a waiting peer it blocks (swarm/give_way.h)
  kGuide,            ///< along a route round the obstacles to the final goal (guide_path.h)
  kYieldRestPoints,  ///< short of the peers' planned stops (aim_rules.h)
  kPinGoal,          ///< a plan to the final goal ends at rest exactly there (aim_rules.h)
};

/// Where candidate paths come from, each with its trigger, in the order they are tried.
enum class CandidateSource {
  /// First, when the straight way to the local goal is in sight and meets no peer (and the back
  /// end stops at the first feasible candidate): feasible, nothing else runs.
  kStraight,
  /// Topo-PRM's paths, A* when it finds none. Without it: A* alone (one path).
  kTopo,
  /// With the front end: the rest of the committed trajectory (candidate_sources.h).
  kCommittedWay,
  /// When no candidate is feasible: round the first one's earliest peer conflict, either side.
  kPeerDetours,
  /// When still none is feasible: come to rest short of that conflict (a waiting plan).
  kWaiting,
};

/// One step of a candidate's solve schedule (solve_schedule.h). A solve step starts a solve at
/// the nominal speed: the first one always, a later one when the CHECK rejected the result so far
/// (skipped when its metric resolves to one already run). A retime step solves the previous
/// attempt's way again, retime_factor times slower, when that attempt came out too fast.
enum class SolveStep {
  kAuto,         ///< in J_s's metric where the way meets a peer (Algorithm 1's test), else plain
  kAutoSwapped,  ///< the metric kAuto does not take
  kPlain,        ///< plain control points (the paper's solve)
  kSmooth,       ///< in J_s's metric (optimizer.smoothness_preconditioner_mu; 0: plain)
  kSlower,       ///< retime when infeasible or over the CHECK's (finer) limits test
  kSlowerIfInfeasible,  ///< retime only when the optimizer calls the result infeasible
};

/// A named pipeline: the paper's algorithm, or the shipped default.
enum class Profile { kDefault, kPaper };

struct Pipeline {
  std::vector<AimRule> aim;
  std::vector<CandidateSource> candidates;
  std::vector<SolveStep> solve;
  [[nodiscard]] bool has(AimRule rule) const;
  [[nodiscard]] bool has(CandidateSource source) const;
  /// The pipeline without a rule or source (an ablation); no-op when absent.
  Pipeline& remove(AimRule rule);
  Pipeline& remove(CandidateSource source);
};

/// The pipeline a profile names.
[[nodiscard]] Pipeline pipelineOf(Profile profile);

/// Empty when the pipeline is valid; otherwise why not: aim rules and candidate sources appear
/// at most once and in the order above, the solve schedule starts with a solve step.
[[nodiscard]] std::string pipelineError(const Pipeline& pipeline);

[[nodiscard]] constexpr bool isRetime(SolveStep step) {
  return step == SolveStep::kSlower || step == SolveStep::kSlowerIfInfeasible;
}

}  // namespace swarmplan::planner

namespace swarmplan {
template <>
struct EnumNames<planner::AimRule> {
  static constexpr std::array table{
      NamedValue{planner::AimRule::kGiveWay, "give_way"},
      NamedValue{planner::AimRule::kGuide, "guide"},
      NamedValue{planner::AimRule::kYieldRestPoints, "yield_rest_points"},
      NamedValue{planner::AimRule::kPinGoal, "pin_goal"}};
};
template <>
struct EnumNames<planner::CandidateSource> {
  static constexpr std::array table{
      NamedValue{planner::CandidateSource::kStraight, "straight"},
      NamedValue{planner::CandidateSource::kTopo, "topo"},
      NamedValue{planner::CandidateSource::kCommittedWay, "committed_way"},
      NamedValue{planner::CandidateSource::kPeerDetours, "peer_detours"},
      NamedValue{planner::CandidateSource::kWaiting, "waiting"}};
};
template <>
struct EnumNames<planner::SolveStep> {
  static constexpr std::array table{
      NamedValue{planner::SolveStep::kAuto, "auto"},
      NamedValue{planner::SolveStep::kAutoSwapped, "auto_swapped"},
      NamedValue{planner::SolveStep::kPlain, "plain"},
      NamedValue{planner::SolveStep::kSmooth, "smooth"},
      NamedValue{planner::SolveStep::kSlower, "slower"},
      NamedValue{planner::SolveStep::kSlowerIfInfeasible, "slower_if_infeasible"}};
};
template <>
struct EnumNames<planner::Profile> {
  static constexpr std::array table{NamedValue{planner::Profile::kDefault, "default"},
                                    NamedValue{planner::Profile::kPaper, "paper"}};
};
}  // namespace swarmplan
