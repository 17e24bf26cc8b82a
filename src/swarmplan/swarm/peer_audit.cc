#include "swarmplan/swarm/peer_audit.h"

#include <algorithm>
#include <utility>

namespace swarmplan::swarm {

const ParamTable<PeerAuditOptions>& peerAuditParams() {
  static const ParamTable<PeerAuditOptions> t = [] {
    using P = PeerAuditOptions;
    ParamTable<P> p;
    p.number("audit_state_bound_m", &P::state_bound_m, 0.1, 100, "m",
             "a peer's state this far from its committed trajectory at the state's stamp "
             "disagrees with it");
    p.integer("audit_disagreements", &P::disagreements, 1, 100000,
              "a peer is flagged when its disagreeing states, less a quarter of its agreeing "
              "ones, reach this");
    p.number("audit_goal_hold_s", &P::goal_hold_s, 0.1, 3600, "s",
             "a peer resting on another drone's goal this long is flagged");
    p.number("audit_hold_radius_m", &P::hold_radius_m, 0.01, 10, "m",
             "on a goal: resting this close to it");
    p.number("blocked_after_s", &P::blocked_after_s, 0.1, 36000, "s",
             "the DDS agent ends a flight whose goal one peer blocked this long (exit 4)");
    p.number("blocked_clear_s", &P::clear_s, 0, 3600, "s",
             "a blocked goal clear this long is no longer blocked");
    return p;
  }();
  return t;
}

PeerAudit::PeerAudit(int own_id, PeerAuditOptions options, std::map<int, Vec3> goals,
                     double separation_m)
    : own_id_(own_id),
      options_(options),
      goals_(std::move(goals)),
      separation_m_(separation_m) {}

void PeerAudit::flag(int id, PeerFlagReason reason, TimeS now) {
  if (!flagged_.emplace(id, reason).second) return;
  flags_.push_back({id, reason, now});
}

void PeerAudit::onState(int id, TimeS stamp_s, const Vec3& position,
                        const traj::UniformBspline* committed, TimeS now) {
  if (id == own_id_ || committed == nullptr || committed->numControlPoints() == 0) return;
  // Before the trajectory's start the peer flew an earlier one: nothing to compare.
  if (stamp_s < committed->startTime()) return;
  const double off = (committed->position(stamp_s) - position).norm();
  double& score = disagreeing_[id];
  score = off > options_.state_bound_m ? score + 1.0 : std::max(0.0, score - 0.25);
  if (score >= options_.disagreements) flag(id, PeerFlagReason::kDisagrees, now);
}

void PeerAudit::onTwoWriters(int id, TimeS now) {
  if (id != own_id_) flag(id, PeerFlagReason::kTwoWriters, now);
}

void PeerAudit::update(const PeerStore& peers, TimeS now) {
  const auto own_goal = goals_.find(own_id_);
  std::optional<int> blocker;
  for (const int id : peers.peerIds()) {
    const PeerEntry* committed = peers.committed(id);
    if (committed == nullptr) continue;
    const traj::UniformBspline& tr = committed->traj;
    const Vec3 rest = tr.position(tr.endTime());
    // On another drone's mission goal (not its own), at rest there.
    const bool on_goal =
        tr.endTime() <= now && std::any_of(goals_.begin(), goals_.end(), [&](const auto& g) {
          return g.first != id && (rest - g.second).norm() <= options_.hold_radius_m;
        });
    if (on_goal) {
      const TimeS since = resting_on_.try_emplace(id, now).first->second;
      if (now - since >= options_.goal_hold_s) flag(id, PeerFlagReason::kHoldsAGoal, now);
    } else {
      resting_on_.erase(id);
    }
    // This drone's goal: a peer resting closer than the separation leaves no plan ending there.
    // It blocks for good when it is flagged or parked at its own goal; a peer resting on its
    // way (waiting, or not yet started) is the liveness mechanisms' to resolve.
    const auto peer_goal = goals_.find(id);
    const bool parked =
        peer_goal != goals_.end() && (rest - peer_goal->second).norm() <= options_.hold_radius_m;
    if (own_goal != goals_.end() && (rest - own_goal->second).norm() < separation_m_ &&
        (flagged(id) || parked) && (!blocker || (block_ && block_->id == id))) {
      blocker = id;
    }
  }
  if (blocker && block_ && block_->id == *blocker) {
    block_->seen_s = now;
  } else if (blocker && (!block_ || now - block_->seen_s > options_.clear_s)) {
    block_ = GoalBlock{*blocker, now, now};
  } else if (!blocker && block_ && now - block_->seen_s > options_.clear_s) {
    block_.reset();
  }
}

}  // namespace swarmplan::swarm
