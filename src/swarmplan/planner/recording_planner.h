// A TrajectoryPlanner that forwards to another one and keeps what passed through it: the
// requests (to replay them in benchmarks) and/or the results (for pictures and timing logs).
#pragma once

#include <vector>

#include "swarmplan/planner/plan_types.h"

namespace swarmplan::planner {

class RecordingPlanner final : public TrajectoryPlanner {
 public:
  /// Either log may be null. Both must outlive the planner.
  RecordingPlanner(TrajectoryPlanner* inner, std::vector<PlanRequest>* requests,
                   std::vector<PlanResult>* results)
      : inner_(inner), requests_(requests), results_(results) {}

  PlanResult plan(const PlanRequest& request) override {
    if (requests_ != nullptr) requests_->push_back(request);
    PlanResult r = inner_->plan(request);
    if (results_ != nullptr) results_->push_back(r);
    return r;
  }

 private:
  TrajectoryPlanner* inner_;
  std::vector<PlanRequest>* requests_;
  std::vector<PlanResult>* results_;
};

}  // namespace swarmplan::planner
