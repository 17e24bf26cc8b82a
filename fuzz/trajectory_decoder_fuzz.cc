// libFuzzer target: bytes -> a received DDS trajectory sample (every field, the control point
// sequence of any length up to the IDL bound) -> dds::decode; every decoded message then goes
// through the received-message validator swarm::checkMessage with a scenario's options (the
// roster {0..4} of paper_table1-like drones, receiver 0, its map bounds and dynamic limits, as
// setup::messageCheckOptions builds them), and where a received one goes: swarm::PeerStore
// (the same validator, then the token bucket and the (stamp, seq) order) and, when stored,
// TrajectoryMsg::toBspline evaluated across its time span. Nothing may crash or throw, and the
// store must agree with checkMessage: its verdict on a fresh store is checkMessage's, and the
// same message a second time is stale. A stored one then meets the peer audit
// (swarm/peer_audit.h) with a state read from the rest of the input (f64 stamp, 3 f64 position):
// the audit flags only the sender, and a blocked goal names it.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "swarmplan/dds/message_codec.h"
#include "swarmplan/swarm/message_check.h"
#include "swarmplan/swarm/peer_audit.h"
#include "swarmplan/swarm/peer_store.h"

namespace {

using swarmplan::dds::TrajectorySample;

/// Reads little-endian fields from the front of the input; past its end every field is 0.
struct Bytes {
  const std::uint8_t* data;
  std::size_t size;
  template <class T>
  T take() {
    T v{};
    const std::size_t n = size < sizeof(T) ? size : sizeof(T);
    if (n > 0) std::memcpy(&v, data, n);
    data += n;
    size -= n;
    return v;
  }
};

/// A sample as Cyclone would hand it over, any bit pattern in every field. Input layout
/// (fuzz/make_corpus.py writes seeds in it): f64 now, i32 agent_id, u64 seq, u8 kind,
/// f64 stamp_s, f64 start_time_s, f64 dt_s, i32 degree, f64 radius_m, u16 doubles, then that many
/// f64 control point coordinates (up to the IDL bound 1536; fewer when the input ends).
TrajectorySample sampleFrom(Bytes& in, std::vector<double>* points) {
  TrajectorySample s{};
  s.agent_id = in.take<std::int32_t>();
  s.seq = in.take<std::uint64_t>();
  s.kind = in.take<std::uint8_t>();
  s.stamp_s = in.take<double>();
  s.start_time_s = in.take<double>();
  s.dt_s = in.take<double>();
  s.degree = in.take<std::int32_t>();
  s.radius_m = in.take<double>();
  const std::size_t n = in.take<std::uint16_t>() % 1537;
  points->clear();
  for (std::size_t i = 0; i < n && in.size > 0; ++i) points->push_back(in.take<double>());
  s.control_points._buffer = points->data();
  s.control_points._length = static_cast<std::uint32_t>(points->size());
  s.control_points._maximum = static_cast<std::uint32_t>(points->size());
  s.control_points._release = false;
  return s;
}

/// A receiver's validator options as setup::messageCheckOptions makes them for a scenario like
/// configs/scenarios/paper_table1.yaml with 5 drones: roster 0..4, bounds
/// [-20, 20] x [-15, 15] x [0, 2] m, v_max 2 m/s, max(a_max 2, brake 4) m/s^2.
swarmplan::swarm::MessageCheckOptions checkOptions() {
  swarmplan::swarm::MessageCheckOptions o;
  o.roster = {0, 1, 2, 3, 4};
  o.bounds_min = swarmplan::Vec3(-20.0, -15.0, 0.0);
  o.bounds_max = swarmplan::Vec3(20.0, 15.0, 2.0);
  o.v_max_mps = 2.0;
  o.a_max_mps2 = 4.0;
  return o;
}

/// A broken invariant: abort, so that libFuzzer keeps the input as a crash.
void require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  const double now = in.take<double>();
  std::vector<double> points;
  const TrajectorySample sample = sampleFrom(in, &points);
  swarmplan::traj::TrajectoryMsg msg;
  if (swarmplan::dds::decode(sample, swarmplan::dds::DecodeLimits{}, &msg)) return 0;
  using swarmplan::swarm::MessageVerdict;
  static const swarmplan::swarm::MessageCheckOptions options = checkOptions();
  constexpr int kOwnId = 0;
  const MessageVerdict verdict = swarmplan::swarm::checkMessage(msg, kOwnId, now, options);
  require(swarmplan::swarm::checkMessage(msg, kOwnId, now, options) == verdict);  // pure
  swarmplan::swarm::PeerStore store(kOwnId, swarmplan::swarm::PeerStoreOptions{options, 2.0});
  const swarmplan::swarm::InsertResult first = store.accept(msg, now);
  require(first.verdict == verdict);  // a fresh sender: a full bucket, no order yet
  if (!first.accepted()) {
    require(store.rejected() == 1 && store.trajectories().empty());
    return 0;
  }
  require(store.accept(msg, now).verdict == MessageVerdict::kStale);
  const swarmplan::traj::UniformBspline spline = msg.toBspline();
  const double t0 = spline.startTime();
  const double t1 = spline.endTime();
  for (int i = 0; i <= 8; ++i) {
    const double t = t0 + (t1 - t0) * i / 8.0;
    for (int order = 0; order <= 3; ++order) (void)spline.evaluate(t, order);
  }
  require(store.trajectories().size() == 1);
  // The peer audit on what was stored: any state against it, the goal watch at that time.
  const double stamp = in.take<double>();
  const swarmplan::Vec3 position(in.take<double>(), in.take<double>(), in.take<double>());
  swarmplan::swarm::PeerAuditOptions audit_options;
  audit_options.disagreements = 1;
  audit_options.goal_hold_s = 0.0;
  swarmplan::swarm::PeerAudit audit(kOwnId, audit_options,
                                    {{0, swarmplan::Vec3(0, 0, 1)}, {1, swarmplan::Vec3(5, 0, 1)}},
                                    0.5);
  audit.onState(msg.agent_id, stamp, position, &spline, now);
  audit.update(store, now);
  for (const auto& f : audit.flags()) require(f.id == msg.agent_id);
  if (const auto b = audit.goalBlocked()) require(b->id == msg.agent_id);
  return 0;
}
