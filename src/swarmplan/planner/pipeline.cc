#include "swarmplan/planner/pipeline.h"

#include <fmt/format.h>

#include <algorithm>

namespace swarmplan::planner {
namespace {

/// "" when `items` are distinct and in table order; else the first one out of place.
template <typename E>
std::string orderError(const std::vector<E>& items, const char* what) {
  for (std::size_t i = 1; i < items.size(); ++i) {
    if (enumIndex(items[i]) <= enumIndex(items[i - 1])) {
      return fmt::format("{}: '{}' {} '{}' (allowed: each at most once, in the order {})", what,
                         enumName(items[i]), items[i] == items[i - 1] ? "repeats" : "comes after",
                         enumName(items[i - 1]), enumNamesJoined<E>());
    }
  }
  return "";
}

}  // namespace

bool Pipeline::has(AimRule rule) const {
  return std::find(aim.begin(), aim.end(), rule) != aim.end();
}

bool Pipeline::has(CandidateSource source) const {
  return std::find(candidates.begin(), candidates.end(), source) != candidates.end();
}

Pipeline& Pipeline::remove(AimRule rule) {
  aim.erase(std::remove(aim.begin(), aim.end(), rule), aim.end());
  return *this;
}

Pipeline& Pipeline::remove(CandidateSource source) {
  candidates.erase(std::remove(candidates.begin(), candidates.end(), source), candidates.end());
  return *this;
}

Pipeline pipelineOf(Profile profile) {
  using A = AimRule;
  using C = CandidateSource;
  using S = SolveStep;
  if (profile == Profile::kPaper) {
    // Sec. III as written: aim at the local goal on the straight line, Topo-PRM's candidates
    // (A* when it has none), one plain solve each.
    return {.aim = {}, .candidates = {C::kTopo}, .solve = {S::kPlain}};
  }
  return {.aim = {A::kGiveWay, A::kGuide, A::kYieldRestPoints, A::kPinGoal},
          .candidates = {C::kStraight, C::kTopo, C::kCommittedWay, C::kPeerDetours, C::kWaiting},
          .solve = {S::kAuto, S::kSlower, S::kSlower, S::kAutoSwapped, S::kSlower, S::kSlower}};
}

std::string pipelineError(const Pipeline& p) {
  if (std::string e = orderError(p.aim, "aim"); !e.empty()) return e;
  if (std::string e = orderError(p.candidates, "candidates"); !e.empty()) return e;
  if (p.solve.empty() || isRetime(p.solve.front())) {
    return fmt::format(
        "solve: the schedule must start with a solve step (allowed first: auto, auto_swapped, "
        "plain, smooth; got {})",
        p.solve.empty() ? std::string("an empty list") : std::string(enumName(p.solve.front())));
  }
  return "";
}

}  // namespace swarmplan::planner
