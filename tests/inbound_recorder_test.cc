// The DDS recorder accepts drone states only from the scenario's roster and only when
// plausible (the trajectory validator is in inbound_test.cc).
#include <gtest/gtest.h>

#include "sim_scenes.h"
#include "swarmplan/config/scenario_loader.h"
#include "swarmplan/dds/swarm_recorder.h"
#include "swarmplan/setup/drone_options.h"

namespace swarmplan {
namespace {

using testing::kJitteryCircle;

TEST(InboundRecorder, StatesOnlyFromTheRosterAndPlausible) {
  const config::Scenario s = config::parseScenario(kJitteryCircle, "a.yaml");
  const swarm::MessageCheckOptions c = setup::messageCheckOptions(s);
  dds::DroneStateMsg st;
  st.agent_id = 4;
  st.stamp_s = 10.0;
  st.position_m = Vec3(1, 2, 1);
  st.velocity_mps = Vec3(1, 0, 0);
  using V = swarm::MessageVerdict;
  EXPECT_EQ(dds::plausibleState(st, 10.01, c), V::kAccepted);
  auto spoof = st;
  spoof.agent_id = 42;  // not a drone of the scenario
  EXPECT_EQ(dds::plausibleState(spoof, 10.01, c), V::kNotInRoster);
  spoof = st;
  spoof.position_m = Vec3(500, 0, 1);
  EXPECT_EQ(dds::plausibleState(spoof, 10.01, c), V::kOutOfBounds);
  spoof = st;
  spoof.velocity_mps = Vec3(30, 0, 0);
  EXPECT_EQ(dds::plausibleState(spoof, 10.01, c), V::kTooFast);
  spoof = st;
  spoof.stamp_s = 10.0 - 1e12;
  EXPECT_EQ(dds::plausibleState(spoof, 10.01, c), V::kStampTooOld);
}

}  // namespace
}  // namespace swarmplan
