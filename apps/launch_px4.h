// The PX4 side of `swarmplan launch --vehicle px4` (docs/px4.md): the checks and the kit before
// anything starts, each agent's PX4 flags, the SITL processes (an XRCE agent and a PX4 instance
// per drone, px4_sitl.h) and the recorder of PX4's odometry, which becomes the flight's states.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "launch_summary.h"
#include "px4_sitl.h"
#include "swarmplan/common/types.h"
#include "swarmplan/dds/px4_recorder.h"
#include "swarmplan/dds/swarm_recorder.h"
#include "swarmplan/runtime/child_process.h"
#include "swarmplan/runtime/state_resampler.h"

namespace swarmplan::apps {

/// PX4 start, EKF alignment, arming and climb: added to the default timeout, and how long the
/// agents wait for each other at their starts.
inline constexpr double kPx4StartupS = 90.0;
/// After SIGTERM an agent lands its PX4 first: how long before SIGKILL.
inline constexpr double kPx4LandingS = 60.0;

/// The kit for `drones` drones (px4_sitl.h: `kit_flag`, else $SWARMPLAN_PX4_KIT, ...). Throws
/// UsageError over 64 drones or without a kit.
std::string px4LaunchKit(const std::string& kit_flag, int drones);

/// The `swarmplan agent` flags of drone i flying PX4 instance i, whose bridge is on DDS domain
/// px4_domain: all wait until every drone is ready at its start before anyone flies.
std::vector<std::string> px4AgentArgs(int i, double tracking_bound_m, int px4_domain);

/// Each PX4 process's CPU time into `f` (per drone: its XRCE agent, its PX4).
void addPx4Cpu(const std::vector<runtime::ChildProcess>& px4_processes, LaunchFigures& f);

/// The SITL processes of a launch and the recorder of their odometry.
class LaunchPx4 {
 public:
  /// Starts an XRCE agent and a PX4 instance per drone (logs in out/px4/), PX4's DDS bridges on
  /// domain px4_domain (the swarm's `domain`, or another when the swarm is secured: PX4's bridge
  /// is not). Call before this process creates any DDS entity: a child would share its sockets.
  LaunchPx4(const std::string& kit, const std::string& out, int drones, int domain, int px4_domain,
            const std::vector<std::string>& params, bool quiet);
  /// Starts recording PX4's odometry (drone i: instance i, resting at starts[i] until it flies)
  /// on a participant without DDS Security in PX4's domain (with `dds_config` when that is not
  /// the swarm's). Call after the swarm's recorder exists.
  /// Records PX4's odometry; `swarm` feeds it the swarm's states (their first `flying` ones
  /// place each vehicle's frame) until stop().
  void listen(dds::SwarmRecorder& swarm, const std::vector<Vec3>& starts,
              const std::function<double()>& clock, const std::string& dds_config);
  [[nodiscard]] const dds::Px4Recorder* recorder() const { return recorder_.get(); }
  /// Stops the recorder, then the processes (SIGTERM, SIGKILL grace_s later).
  void stop(double grace_s);
  /// PX4's odometry until each drone began to land (its counters' land_start_s).
  [[nodiscard]] runtime::StateResampler states(
      const std::vector<AgentProcessReport>& reports) const;
  [[nodiscard]] const std::vector<runtime::ChildProcess>& processes() const { return processes_; }

 private:
  int domain_ = 0;
  int px4_domain_ = 0;
  std::vector<runtime::ChildProcess> processes_;
  dds::SwarmRecorder* swarm_ = nullptr;  // feeds recorder_ until stop()
  std::unique_ptr<dds::Px4Recorder> recorder_;
};

}  // namespace swarmplan::apps
