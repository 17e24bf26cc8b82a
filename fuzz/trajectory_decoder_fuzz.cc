// libFuzzer target: bytes -> a received DDS trajectory sample (every field, the control point
// sequence of any length up to the IDL bound) -> dds::decode; an accepted message then goes
// where a received one goes: swarm::PeerStore::insert (its own validation) and, when stored,
// TrajectoryMsg::toBspline evaluated across its time span. Nothing may crash or throw.
//
// Hook for the received-trajectory validator of the swarm layer (swarm/message_check.*, not on
// this branch yet): call it on `msg` next to PeerStore::insert below.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "swarmplan/dds/message_codec.h"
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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  const double now = in.take<double>();
  std::vector<double> points;
  const TrajectorySample sample = sampleFrom(in, &points);
  swarmplan::traj::TrajectoryMsg msg;
  if (swarmplan::dds::decode(sample, swarmplan::dds::DecodeLimits{}, &msg)) return 0;
  swarmplan::swarm::PeerStore store(/*own_id=*/0, swarmplan::swarm::PeerStoreOptions{});
  if (store.insert(msg, now)) return 0;
  const swarmplan::traj::UniformBspline spline = msg.toBspline();
  const double t0 = spline.startTime();
  const double t1 = spline.endTime();
  for (int i = 0; i <= 8; ++i) {
    const double t = t0 + (t1 - t0) * i / 8.0;
    for (int order = 0; order <= 3; ++order) (void)spline.evaluate(t, order);
  }
  (void)store.trajectories();
  return 0;
}
