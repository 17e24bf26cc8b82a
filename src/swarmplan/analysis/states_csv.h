// states.csv: "t,agent,x,y,z,vx,vy,vz", every agent at the same instants, time ascending.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "swarmplan/common/types.h"

namespace swarmplan::analysis {

/// All agents at one instant.
struct StateSample {
  double t_s = 0.0;
  std::vector<Vec3> positions;
  std::vector<Vec3> velocities;
};

void writeStatesHeader(std::ostream& out);
void writeStates(std::ostream& out, const StateSample& sample);
/// Reads a states.csv; throws std::runtime_error naming the line on malformed input or when the
/// agents of an instant are incomplete.
std::vector<StateSample> readStatesCsv(const std::string& path);

}  // namespace swarmplan::analysis
