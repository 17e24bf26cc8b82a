# The flown state of one swarmplan drone (swarmplan::dds::DroneStateMsg).
# ROS 2 view of the DDS type swarmplan_msgs::msg::dds_::DroneState_ (idl/swarmplan_msgs.idl),
# topic /swarmplan/state (DDS rt/swarmplan/state): best effort, keep-last 1, volatile.
# Field order and types match the IDL one to one; the IDL marks agent_id as the DDS key.

uint8 STATUS_IDLE=0                 # DroneStateMsg::Status::kIdle
uint8 STATUS_FLYING=1               # kFlying
uint8 STATUS_DONE=2                 # kDone: at the goal
uint8 STATUS_STOPPED=3              # kStopped: safe stop after failures

int32 agent_id                      # 0..100000 (DDS key)
float64 stamp_s                     # sender time of the state, s (wall clock)
float64[3] position                 # m, world frame
float64[3] velocity                 # m/s, world frame
uint8 status                        # STATUS_*
