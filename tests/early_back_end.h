// The planner as it was when the seeded regression flights were found, before rest-point
// yielding, peer detours, waiting plans, the committed way, the limits retime and the smoothness
// preconditioner: those flights are flown with it so that they still show the case they pin.
#pragma once

#include "swarmplan/config/scenario.h"

namespace swarmplan::testing {

inline void useEarlyBackEnd(config::Scenario& s) {
  using planner::AimRule;
  using planner::CandidateSource;
  using planner::SolveStep;
  s.planner.pipeline.aim = {AimRule::kGiveWay, AimRule::kGuide, AimRule::kPinGoal};
  s.planner.pipeline.candidates = {CandidateSource::kStraight, CandidateSource::kTopo};
  s.planner.pipeline.solve = {SolveStep::kPlain, SolveStep::kSlowerIfInfeasible,
                              SolveStep::kSlowerIfInfeasible};
  s.planner.optimizer.polish_swarm_margin_m = 0.0;
  s.planner.optimizer.smoothness_preconditioner_mu = 0.0;
}

}  // namespace swarmplan::testing
