#include "swarmplan/analysis/states_csv.h"

#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace swarmplan::analysis {

void writeStatesHeader(std::ostream& out) { out << "t,agent,x,y,z,vx,vy,vz\n"; }

void writeStates(std::ostream& out, const StateSample& s) {
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    const Vec3& p = s.positions[i];
    const Vec3& v = s.velocities[i];
    out << fmt::format("{:.4f},{},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f},{:.5f}\n", s.t_s, i, p.x(),
                       p.y(), p.z(), v.x(), v.y(), v.z());
  }
}

std::vector<StateSample> readStatesCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot open {}", path));
  std::string line;
  std::getline(in, line);
  if (line.rfind("t,agent,x,y,z,vx,vy,vz", 0) != 0) {
    throw std::runtime_error(fmt::format("{}:1: expected header t,agent,x,y,z,vx,vy,vz", path));
  }
  std::vector<StateSample> samples;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    double t = 0;
    int agent = 0;
    double x[6];
    if (std::sscanf(line.c_str(), "%lf,%d,%lf,%lf,%lf,%lf,%lf,%lf", &t, &agent, &x[0], &x[1], &x[2],
                    &x[3], &x[4], &x[5]) != 8) {
      throw std::runtime_error(fmt::format("{}:{}: malformed row '{}'", path, lineno, line));
    }
    if (agent == 0) {
      samples.push_back(StateSample{t, {}, {}});
    }
    if (samples.empty() || agent != static_cast<int>(samples.back().positions.size()) ||
        t != samples.back().t_s) {
      throw std::runtime_error(
          fmt::format("{}:{}: agent {} at t={} out of order", path, lineno, agent, t));
    }
    samples.back().positions.emplace_back(x[0], x[1], x[2]);
    samples.back().velocities.emplace_back(x[3], x[4], x[5]);
  }
  for (std::size_t k = 1; k < samples.size(); ++k) {
    if (samples[k].positions.size() != samples[0].positions.size()) {
      throw std::runtime_error(fmt::format("{}: instant t={} has {} agents, expected {}", path,
                                           samples[k].t_s, samples[k].positions.size(),
                                           samples[0].positions.size()));
    }
  }
  return samples;
}

}  // namespace swarmplan::analysis
