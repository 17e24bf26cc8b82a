// Embedding swarmplan in your own stack: plan one trajectory with the Planner, then fly two
// Agents that swap places over a Transport this program implements itself (an in-memory radio
// with a fixed delay), driven by this program's own clock. Only swarmplan::core is used.
#include <swarmplan/comm/transport.h>
#include <swarmplan/map/esdf.h>
#include <swarmplan/map/occupancy_grid.h>
#include <swarmplan/planner/planner.h>
#include <swarmplan/swarm/agent.h>

#include <algorithm>
#include <cstdio>
#include <deque>
#include <memory>
#include <vector>

using namespace swarmplan;

namespace {

/// A shared radio: every message reaches every other endpoint `delay_s` after it was sent.
class Radio {
 public:
  explicit Radio(double delay_s) : delay_s_(delay_s) {}
  struct InFlight {
    int from;
    double arrive_s;
    traj::TrajectoryMsg msg;
  };
  void send(int from, double now_s, const traj::TrajectoryMsg& msg) {
    air_.push_back({from, now_s + delay_s_, msg});
  }
  std::vector<traj::TrajectoryMsg> receive(int to, double now_s, std::size_t* cursor) const {
    std::vector<traj::TrajectoryMsg> out;
    while (*cursor < air_.size() && air_[*cursor].arrive_s <= now_s) {
      if (air_[*cursor].from != to) out.push_back(air_[*cursor].msg);
      ++*cursor;
    }
    return out;
  }

 private:
  double delay_s_;
  std::deque<InFlight> air_;  // in send order, so in arrival order (one fixed delay)
};

/// The user's transport: one endpoint of the radio, implementing swarmplan's interface.
class RadioTransport final : public comm::Transport<traj::TrajectoryMsg> {
 public:
  RadioTransport(Radio* radio, int id) : radio_(radio), id_(id) {}
  void publish(TimeS now_s, const traj::TrajectoryMsg& msg) override {
    radio_->send(id_, now_s, msg);
  }
  std::vector<traj::TrajectoryMsg> poll(TimeS now_s) override {
    return radio_->receive(id_, now_s, &cursor_);
  }

 private:
  Radio* radio_;
  int id_;
  std::size_t cursor_ = 0;
};

}  // namespace

int main() {
  // A 12 x 6 x 3 m room with one pillar in the middle.
  map::WorldMap world;
  world.bounds = {Vec3(-6, -3, 0), Vec3(6, 3, 3)};
  world.resolution_m = 0.2;
  world.obstacles.push_back(map::Box{Vec3(-0.5, -0.5, 0), Vec3(0.5, 0.5, 3)});
  planner::PlannerOptions po;  // defaults: 0.2 m radius, 2 m/s, 2 m/s^2
  const map::OccupancyGrid inflated = map::rasterize(world, po.radius_m + po.safety_margin_m);
  const map::Esdf esdf(map::rasterize(world, 0.0));
  planner::Planner planner(po, &inflated, &esdf);

  // 1. One trajectory with the Planner.
  planner::PlanRequest req;
  req.start.pos_m = Vec3(-4, 0, 1.5);
  req.local_goal = Vec3(4, 0, 1.5);
  const planner::PlanResult plan = planner.plan(req);
  std::printf("planned: %s, %d topological candidates, %.2f s to the goal\n",
              planner::toString(plan.status), plan.topo_paths,
              plan.ok() ? plan.trajectory.endTime() : 0.0);
  if (!plan.ok()) {
    std::printf("reason: %s\n", plan.reason.c_str());
    return 1;
  }

  // 2. Two Agents swapping ends of the room, 60 ms radio delay, delay check on (cdd).
  Radio radio(0.06);
  const Vec3 starts[2] = {Vec3(-4, 0.3, 1.5), Vec3(4, -0.3, 1.5)};
  std::vector<std::unique_ptr<swarm::Agent>> agents;
  std::vector<RadioTransport> links;
  for (int i = 0; i < 2; ++i) {
    swarm::AgentOptions ao;
    ao.id = i;
    ao.goal = starts[1 - i];
    ao.radius_m = po.radius_m;
    ao.separation_m = 2 * po.radius_m + po.safety_margin_m;
    ao.knot_span_s = po.knot_span_s;
    ao.delay_check.window_s = 0.06 + 0.05;  // δ_DC: the radio's delay + 50 ms
    // Each plan is charged 10 ms of this program's clock.
    agents.push_back(std::make_unique<swarm::Agent>(
        ao, starts[i], 0.0, &planner, [](const planner::PlanResult&) { return 0.01; }));
    links.emplace_back(&radio, i);
  }
  double min_distance_m = 1e9;
  const double dt = 0.01;
  for (int k = 0; k <= 3000; ++k) {  // 30 s of this program's clock
    const double now = k * dt;
    for (int i = 0; i < 2; ++i) {
      for (const auto& msg : agents[i]->step(now, links[i].poll(now))) links[i].publish(now, msg);
    }
    // Perfect tracking: each drone is where its committed trajectory says.
    const Vec3 p0 = agents[0]->committed().position(now);
    const Vec3 p1 = agents[1]->committed().position(now);
    min_distance_m = std::min(min_distance_m, (p0 - p1).norm());
  }
  for (int i = 0; i < 2; ++i) {
    const auto& st = agents[i]->stats();
    const Vec3 end = agents[i]->committed().position(30.0);
    const bool home = (end - starts[1 - i]).norm() < 0.3;
    std::printf(
        "agent %d %s: %d replans, %d failed, %d delay-check failures, end (%.2f, %.2f, %.2f)\n", i,
        home ? "at goal" : "NOT at goal", st.replans, st.plan_failures, st.delay_check_failures,
        end.x(), end.y(), end.z());
  }
  std::printf("closest approach: %.3f m (radii sum %.2f m)\n", min_distance_m, 2 * po.radius_m);
  return min_distance_m > 2 * po.radius_m ? 0 : 1;
}
