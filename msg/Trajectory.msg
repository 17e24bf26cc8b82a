# One broadcast trajectory of a swarmplan drone: a uniform B-spline (swarmplan::traj::TrajectoryMsg).
# ROS 2 view of the DDS type swarmplan_msgs::msg::dds_::Trajectory_ (idl/swarmplan_msgs.idl);
# build it in a ROS 2 package named swarmplan_msgs to echo the swarm's topics:
#   /swarmplan/trajectory  (DDS rt/swarmplan/trajectory)  every message; reliable, keep-last 8,
#                                                         volatile
#   /swarmplan/committed   (DDS rt/swarmplan/committed)   committed messages; reliable,
#                                                         keep-last 1, transient-local
# Field order and types match the IDL one to one (plain CDR, so the wire format is identical).
# The IDL marks agent_id as the DDS key (one instance per drone); .msg has no keys, ROS 2
# readers simply see a keyless stream.
#
# Mapping to TrajectoryMsg: kind KIND_NEW = Kind::kNew, KIND_COMMITTED = Kind::kCommitted,
# KIND_BRAKE = Kind::kBrake (an emergency stop, executed like a committed one);
# control_points = the Vec3 control points flattened x0,y0,z0,x1,y1,z1,...

uint8 KIND_NEW=0
uint8 KIND_COMMITTED=1
uint8 KIND_BRAKE=2
uint32 MAX_CONTROL_POINTS=512

int32 agent_id                      # sender id, 0..100000 (DDS key)
uint64 seq                          # per-sender message counter, strictly increasing
uint8 kind                          # KIND_NEW (under delay check), KIND_COMMITTED or KIND_BRAKE
float64 stamp_s                     # sender time when the message was made, s (wall clock)
float64 start_time_s                # spline start time t0, s
float64 dt_s                        # knot span, s
int32 degree                        # spline degree (3)
float64[<=1536] control_points      # m, x,y,z flattened, at most MAX_CONTROL_POINTS points
float64 radius_m                    # sender body radius, m
