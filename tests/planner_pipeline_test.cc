// The liveness pipeline (planner/pipeline.h) and the solve schedule (planner/solve_schedule.h):
// the lists' rules, the profiles, and the schedule's order of attempts against a scripted
// optimizer whose answers are known.
#include <gtest/gtest.h>

#include "scenario_text.h"

#include <string>
#include <vector>

#include "swarmplan/config/config_error.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/planner/pipeline.h"
#include "swarmplan/planner/solve_schedule.h"

namespace swarmplan::planner {
namespace {

using S = SolveStep;

TEST(Pipeline, DefaultHoldsEveryStageInOrderAndPaperOnlyTheTopologicalFrontEnd) {
  const Pipeline d = pipelineOf(Profile::kDefault);
  EXPECT_EQ(pipelineError(d), "");
  EXPECT_EQ(d.aim.size(), EnumNames<AimRule>::table.size());
  EXPECT_EQ(d.candidates.size(), EnumNames<CandidateSource>::table.size());
  EXPECT_EQ(d.solve.front(), S::kAuto);
  const Pipeline p = pipelineOf(Profile::kPaper);
  EXPECT_EQ(pipelineError(p), "");
  EXPECT_TRUE(p.aim.empty());
  EXPECT_EQ(p.candidates, std::vector<CandidateSource>{CandidateSource::kTopo});
  EXPECT_EQ(p.solve, std::vector<S>{S::kPlain});
}

TEST(Pipeline, ErrorsNameTheItemOutOfOrderRepeatedOrARetimeFirst) {
  Pipeline p = pipelineOf(Profile::kDefault);
  p.candidates = {CandidateSource::kTopo, CandidateSource::kStraight};
  EXPECT_NE(pipelineError(p).find("'straight' comes after 'topo'"), std::string::npos)
      << pipelineError(p);
  p = pipelineOf(Profile::kDefault);
  p.aim = {AimRule::kGuide, AimRule::kGuide};
  EXPECT_NE(pipelineError(p).find("'guide' repeats"), std::string::npos) << pipelineError(p);
  p = pipelineOf(Profile::kDefault);
  p.solve = {S::kSlower, S::kPlain};
  EXPECT_NE(pipelineError(p).find("must start with a solve step"), std::string::npos);
  p.solve.clear();
  EXPECT_NE(pipelineError(p).find("an empty list"), std::string::npos);
}

TEST(Pipeline, RemoveTakesOneItemOut) {
  Pipeline p = pipelineOf(Profile::kDefault);
  p.remove(CandidateSource::kWaiting).remove(AimRule::kGuide);
  EXPECT_FALSE(p.has(CandidateSource::kWaiting));
  EXPECT_FALSE(p.has(AimRule::kGuide));
  EXPECT_TRUE(p.has(CandidateSource::kPeerDetours));
  EXPECT_EQ(p.candidates.size(), EnumNames<CandidateSource>::table.size() - 1);
}

/// A scripted optimizer: infeasible above `feasible_below_mps`, over the CHECK's limits above
/// `limits_below_mps`, rejected by the CHECK in metric `rejected_mu`; it records every call.
struct Script {
  double feasible_below_mps = 10.0;
  double limits_below_mps = 10.0;
  double rejected_mu = -1.0;
  int evaluations_per_solve = 100;
  struct Call {
    double mu, speed;
  };
  std::vector<Call> calls;
  int limit_tests = 0;

  SolveCallbacks callbacks() {
    SolveCallbacks cb;
    cb.solve = [this](double mu, double speed) {
      calls.push_back({mu, speed});
      SolveAttempt a;
      a.infeasible = speed >= feasible_below_mps;
      a.usable = !a.infeasible;
      a.evaluations = evaluations_per_solve;
      a.cost = speed;
      // The trajectory carries the call's speed and μ, so the outcome says which call it is.
      Eigen::Matrix3Xd q = Eigen::Matrix3Xd::Zero(3, 4);
      q.row(0).setConstant(speed);
      q.row(1).setConstant(mu);
      a.trajectory = traj::UniformBspline(q, 0.0, 0.1);
      a.note = "solve";
      return a;
    };
    cb.within_limits = [this](const traj::UniformBspline& t) {
      ++limit_tests;
      return t.controlPoints()(0, 0) < limits_below_mps;
    };
    cb.check = [this](const traj::UniformBspline& t) {
      if (t.controlPoints()(0, 0) >= limits_below_mps) {
        return CheckVerdict{CandidateVerdict::kLimits, "; CHECK: limits"};
      }
      if (t.controlPoints()(1, 0) == rejected_mu) {
        return CheckVerdict{CandidateVerdict::kPeer, "; CHECK: peer"};
      }
      return CheckVerdict{};
    };
    return cb;
  }
};

SolveSchedule schedule(std::vector<S> steps, double mu, bool meets_peer) {
  return {.steps = std::move(steps),
          .retime_factor = 0.5,
          .nominal_speed_mps = 2.0,
          .mu = mu,
          .meets_peer = meets_peer,
          .evaluation_budget = 1000};
}

TEST(SolveSchedule, RetimesSlowerWhileInfeasibleAndStopsAtTheFirstFeasible) {
  Script sc;
  sc.feasible_below_mps = 0.9;  // 2.0 and 1.0 are infeasible, 0.5 is not
  const CandidateOutcome c = runSolveSchedule(
      schedule({S::kPlain, S::kSlower, S::kSlower, S::kSlower}, 0.0, false), sc.callbacks());
  ASSERT_EQ(sc.calls.size(), 3u);
  EXPECT_DOUBLE_EQ(sc.calls[0].speed, 2.0);
  EXPECT_DOUBLE_EQ(sc.calls[1].speed, 1.0);
  EXPECT_DOUBLE_EQ(sc.calls[2].speed, 0.5);
  EXPECT_TRUE(c.feasible()) << c.note;
  EXPECT_EQ(c.evaluations, 300);
}

TEST(SolveSchedule, OnlySlowerRetimesAResultOverTheChecksLimits) {
  Script sc;
  sc.limits_below_mps = 1.5;  // the optimizer accepts 2.0, the CHECK's limits test does not
  const CandidateOutcome on =
      runSolveSchedule(schedule({S::kPlain, S::kSlower}, 0.0, false), sc.callbacks());
  EXPECT_EQ(sc.calls.size(), 2u);
  EXPECT_TRUE(on.feasible()) << on.note;
  Script off;
  off.limits_below_mps = 1.5;
  const CandidateOutcome rejected =
      runSolveSchedule(schedule({S::kPlain, S::kSlowerIfInfeasible}, 0.0, false), off.callbacks());
  EXPECT_EQ(off.calls.size(), 1u);
  EXPECT_EQ(off.limit_tests, 0);
  EXPECT_EQ(rejected.verdict, CandidateVerdict::kLimits);
}

TEST(SolveSchedule, ASecondSolveRunsInTheOtherMetricOnlyWhenTheCheckRejects) {
  const std::vector<S> steps{S::kAuto, S::kAutoSwapped};
  // A way that meets a peer: J_s's metric first. Accepted: no second solve.
  Script accepted;
  EXPECT_TRUE(runSolveSchedule(schedule(steps, 0.005, true), accepted.callbacks()).feasible());
  ASSERT_EQ(accepted.calls.size(), 1u);
  EXPECT_DOUBLE_EQ(accepted.calls[0].mu, 0.005);
  // Rejected in J_s's metric: the plain solve follows, and its result is the outcome.
  Script rejected;
  rejected.rejected_mu = 0.005;
  const CandidateOutcome c = runSolveSchedule(schedule(steps, 0.005, true), rejected.callbacks());
  ASSERT_EQ(rejected.calls.size(), 2u);
  EXPECT_DOUBLE_EQ(rejected.calls[1].mu, 0.0);
  EXPECT_TRUE(c.feasible());
  EXPECT_EQ(c.evaluations, 200);
  EXPECT_NE(c.note.find("| plain: "), std::string::npos) << c.note;
  // A way clear of peers starts plainly.
  Script clear;
  clear.rejected_mu = 0.0;
  (void)runSolveSchedule(schedule(steps, 0.005, false), clear.callbacks());
  ASSERT_EQ(clear.calls.size(), 2u);
  EXPECT_DOUBLE_EQ(clear.calls[0].mu, 0.0);
  EXPECT_DOUBLE_EQ(clear.calls[1].mu, 0.005);
}

TEST(SolveSchedule, ASolveInAMetricAlreadyRunIsSkipped) {
  // μ = 0: both metrics are plain, the second solve would repeat the first.
  Script sc;
  sc.rejected_mu = 0.0;
  const CandidateOutcome c =
      runSolveSchedule(schedule({S::kAuto, S::kAutoSwapped}, 0.0, true), sc.callbacks());
  EXPECT_EQ(sc.calls.size(), 1u);
  EXPECT_EQ(c.verdict, CandidateVerdict::kPeer);
}

TEST(SolveSchedule, TheBudgetEndsRetimesAndLaterSolves) {
  Script sc;
  sc.feasible_below_mps = 0.1;  // never feasible
  sc.evaluations_per_solve = 600;
  SolveSchedule s = schedule({S::kPlain, S::kSlower, S::kSlower, S::kSmooth}, 0.005, false);
  const CandidateOutcome c = runSolveSchedule(s, sc.callbacks());
  ASSERT_EQ(sc.calls.size(), 2u);  // 600, 1200 >= 1000: neither the third retime nor kSmooth
  EXPECT_EQ(c.evaluations, 1200);
  EXPECT_NE(c.note.find("budget of the replan spent"), std::string::npos) << c.note;
}

TEST(SolveSchedule, APathTooShortToOptimizeEndsTheSchedule) {
  int calls = 0;
  SolveCallbacks cb;
  cb.solve = [&](double, double) {
    ++calls;
    SolveAttempt a;
    a.too_short = true;
    return a;
  };
  cb.within_limits = [](const traj::UniformBspline&) { return true; };
  cb.check = [](const traj::UniformBspline&) { return CheckVerdict{}; };
  const CandidateOutcome c =
      runSolveSchedule(schedule({S::kPlain, S::kSlower, S::kSmooth}, 0.005, false), cb);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(c.verdict, CandidateVerdict::kPathTooShort);
}

}  // namespace
}  // namespace swarmplan::planner

namespace swarmplan::config {
namespace {

const std::string& kTwo = testing::kTwoDrones;

std::string errorOf(const std::string& yaml) {
  try {
    (void)parseScenario(yaml, "p.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioPipeline, ListsAndProfileLoad) {
  const Scenario d = parseScenario(kTwo, "d.yaml");
  EXPECT_EQ(pipelineError(d.planner.pipeline), "");
  EXPECT_TRUE(d.planner.pipeline.has(planner::CandidateSource::kWaiting));
  const Scenario p = parseScenario(kTwo + "planner: {profile: paper}\n", "p.yaml");
  EXPECT_EQ(p.planner.pipeline.candidates,
            std::vector<planner::CandidateSource>{planner::CandidateSource::kTopo});
  EXPECT_EQ(p.planner.stop_after_feasible, 0);
  const Scenario a =
      parseScenario(kTwo + "planner: {aim: [guide], candidates: [topo, waiting]}\n", "a.yaml");
  EXPECT_EQ(a.planner.pipeline.aim, std::vector<planner::AimRule>{planner::AimRule::kGuide});
  EXPECT_FALSE(a.planner.pipeline.has(planner::CandidateSource::kStraight));
  EXPECT_TRUE(a.planner.pipeline.has(planner::CandidateSource::kWaiting));
  const Scenario none = parseScenario(kTwo + "planner: {aim: []}\n", "n.yaml");
  EXPECT_TRUE(none.planner.pipeline.aim.empty());
}

TEST(ScenarioPipeline, ARemovedSwitchNamesItsReplacement) {
  const std::string e = errorOf(kTwo + "planner: {keep_committed_way: off}\n");
  EXPECT_NE(e.find("planner.keep_committed_way"), std::string::npos) << e;
  EXPECT_NE(e.find("remove 'committed_way' from planner.candidates"), std::string::npos) << e;
  const std::string order = errorOf(kTwo + "planner: {candidates: [waiting, topo]}\n");
  EXPECT_NE(order.find("'topo' comes after 'waiting'"), std::string::npos) << order;
  const std::string unknown = errorOf(kTwo + "planner: {candidates: [topo, teleport]}\n");
  EXPECT_NE(unknown.find("'teleport' is not allowed"), std::string::npos) << unknown;
}

}  // namespace
}  // namespace swarmplan::config
