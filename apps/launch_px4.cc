#include "launch_px4.h"

#include <fmt/format.h>

#include "swarmplan/common/check.h"

namespace swarmplan::apps {

std::string px4LaunchKit(const std::string& kit_flag, int drones) {
  if (drones > 64) throw UsageError(fmt::format("--vehicle px4: {} drones, at most 64", drones));
  return findPx4Kit(kit_flag);  // before anything starts: no kit, a clear message
}

std::vector<std::string> px4AgentArgs(int i, double tracking_bound_m, int px4_domain) {
  return {"--vehicle",
          "px4",
          "--px4-instance",
          std::to_string(i),
          "--px4-domain",
          std::to_string(px4_domain),
          "--px4-tracking-bound-m",
          fmt::format("{}", tracking_bound_m),
          "--wait-peers-s",
          fmt::format("{}", kPx4StartupS)};
}

void addPx4Cpu(const std::vector<runtime::ChildProcess>& px4_processes, LaunchFigures& f) {
  for (std::size_t k = 0; k < px4_processes.size(); ++k) {  // per drone: its XRCE agent, its PX4
    const auto& e = px4_processes[k].exit();
    if (e) (k % 2 == 0 ? f.xrce_agent_cpu_s : f.px4_cpu_s).push_back(e->cpuS());
  }
}

LaunchPx4::LaunchPx4(const std::string& kit, const std::string& out, int drones, int domain,
                     int px4_domain, const std::vector<std::string>& params, bool quiet)
    : domain_(domain),
      px4_domain_(px4_domain),
      processes_(startPx4Sitl({kit, out, drones, px4_domain, 10000 + 64 * domain, params})) {
  if (!quiet) {
    fmt::print(
        "  PX4 SITL: {} instances from {} (logs in {}/px4/), their DDS bridges on domain "
        "{}{}\n",
        drones, kit, out, px4_domain,
        px4_domain == domain ? std::string()
                             : fmt::format(" (unsecured; the swarm's topics are secured "
                                           "on domain {})",
                                           domain));
  }
}

void LaunchPx4::listen(dds::SwarmRecorder& swarm, const std::vector<Vec3>& starts,
                       const std::function<double()>& clock, const std::string& dds_config) {
  // On the swarm's domain it joins the recorder's participant's domain (one configuration per
  // domain and process); on its own it creates it with the same configuration.
  const std::string config = px4_domain_ == domain_ ? std::string() : dds_config;
  recorder_ = std::make_unique<dds::Px4Recorder>(dds::ParticipantOptions{px4_domain_, config, {}},
                                                 starts, clock);
  // The swarm's states come from the swarm recorder (its domain, secured or not).
  swarm_ = &swarm;
  swarm.observeStates(
      [rec = recorder_.get()](const dds::DroneStateMsg& st, double now) { rec->onSwarmState(st, now); });
  recorder_->start();
}

void LaunchPx4::stop(double grace_s) {
  if (swarm_ != nullptr) swarm_->observeStates(nullptr);
  swarm_ = nullptr;
  if (recorder_) recorder_->stop();
  stopProcesses(processes_, grace_s);
}

runtime::StateResampler LaunchPx4::states(const std::vector<AgentProcessReport>& reports) const {
  return recorder_->flight(px4LandStarts(reports));
}

}  // namespace swarmplan::apps
