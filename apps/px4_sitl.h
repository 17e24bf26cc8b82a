// `swarmplan launch --vehicle px4`: the PX4 SITL kit (docs/px4.md) found, and per drone one
// Micro XRCE-DDS Agent and one PX4 SITL instance (SIH physics) started in its own working
// directory DIR/px4/px4_I, their logs there.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "launch_summary.h"
#include "swarmplan/runtime/child_process.h"

namespace swarmplan::apps {

/// Where the kit is: `flag`, else $SWARMPLAN_PX4_KIT, else ../shared/px4-sitl from the current
/// directory or from the source tree. Throws UsageError saying how to get one when none is a kit
/// (bin/px4, bin/MicroXRCEAgent, etc/init.d-posix/rcS).
std::string findPx4Kit(const std::string& flag);
/// The kit's directory or nullopt, without throwing (tests skip on nullopt).
std::optional<std::string> px4KitIfPresent(const std::string& flag);

struct Px4SitlOptions {
  std::string kit;
  std::string run_dir;  ///< DIR: DIR/px4/ holds the working directories and logs
  int drones = 0;
  int domain = 0;                   ///< UXRCE_DDS_DOM_ID of every instance
  int udp_port = 8888;              ///< instance I's XRCE agent listens on udp_port + I
  std::vector<std::string> params;  ///< NAME=VALUE, set on every instance (PX4_PARAM_NAME)
};

/// SIGTERM to every process still running, SIGKILL what still runs grace_s later; reaps all.
void stopProcesses(std::vector<runtime::ChildProcess>& children, double grace_s);

/// Each drone's land_start_s from its counters (< 0: none, e.g. its agent died).
std::vector<double> px4LandStarts(const std::vector<AgentProcessReport>& reports);

/// For each drone I an XRCE agent (DIR/px4/px4_I/xrce_agent.log) and PX4 instance I talking
/// to it (SIGTERM to each when the launcher dies).
std::vector<runtime::ChildProcess> startPx4Sitl(const Px4SitlOptions& o);

}  // namespace swarmplan::apps
