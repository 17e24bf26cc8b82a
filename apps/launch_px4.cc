#include "launch_px4.h"

#include <fmt/format.h>

#include "swarmplan/common/check.h"

namespace swarmplan::apps {

std::string px4LaunchKit(const std::string& kit_flag, int drones, bool secured) {
  if (secured) throw UsageError("--security with --vehicle px4: PX4's bridge is not secured");
  if (drones > 64) throw UsageError(fmt::format("--vehicle px4: {} drones, at most 64", drones));
  return findPx4Kit(kit_flag);  // before anything starts: no kit, a clear message
}

std::vector<std::string> px4AgentArgs(int i, double tracking_bound_m) {
  return {"--vehicle",
          "px4",
          "--px4-instance",
          std::to_string(i),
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
                     const std::vector<std::string>& params, bool quiet)
    : domain_(domain),
      processes_(startPx4Sitl({kit, out, drones, domain, 10000 + 64 * domain, params})) {
  if (!quiet) {
    fmt::print("  PX4 SITL: {} instances from {} (logs in {}/px4/)\n", drones, kit, out);
  }
}

void LaunchPx4::listen(const std::vector<Vec3>& starts, const std::function<double()>& clock) {
  recorder_ =
      std::make_unique<dds::Px4Recorder>(dds::ParticipantOptions{domain_, "", {}}, starts, clock);
  recorder_->start();
}

void LaunchPx4::stop(double grace_s) {
  if (recorder_) recorder_->stop();
  stopProcesses(processes_, grace_s);
}

runtime::StateResampler LaunchPx4::states(const std::vector<AgentProcessReport>& reports) const {
  return recorder_->flight(px4LandStarts(reports));
}

}  // namespace swarmplan::apps
