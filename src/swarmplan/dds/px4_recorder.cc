#include "swarmplan/dds/px4_recorder.h"

#include <algorithm>
#include <chrono>

#include "idl/px4_msgs.h"
#include "swarmplan/dds/message_codec.h"
#include "swarmplan/dds/qos.h"
#include "swarmplan/dds/reader.h"
#include "swarmplan/dds/swarm_topics.h"
#include "swarmplan/dds/topic.h"
#include "swarmplan/runtime/px4_frame.h"

namespace swarmplan::dds {

struct Px4Recorder::Impl {
  std::vector<std::unique_ptr<Topic>> topics;
  std::vector<std::unique_ptr<Reader>> odometry;
};

Px4Recorder::Px4Recorder(const ParticipantOptions& participant, std::vector<Vec3> starts,
                         std::function<double()> clock)
    : starts_(std::move(starts)),
      clock_(std::move(clock)),
      participant_(participant),
      impl_(std::make_unique<Impl>()),
      odometry_(starts_.size()),
      frames_(starts_.size()),
      first_flying_s_(starts_.size(), -1.0) {
  const Qos qos = Qos().bestEffort().keepLast(32).volatileDurability();
  for (std::size_t i = 0; i < starts_.size(); ++i) {
    impl_->topics.push_back(
        std::make_unique<Topic>(participant_, px4_msgs_msg_dds__VehicleOdometry__desc,
                                px4TopicPrefix(static_cast<int>(i)) + "out/vehicle_odometry", qos));
    impl_->odometry.push_back(std::make_unique<Reader>(participant_, *impl_->topics.back(), qos));
  }
}

void Px4Recorder::onSwarmState(const DroneStateMsg& st, double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (st.agent_id < 0 || st.agent_id >= static_cast<int>(starts_.size())) return;
  const auto i = static_cast<std::size_t>(st.agent_id);
  if (first_flying_s_[i] >= 0.0 || st.status != DroneStateMsg::Status::kFlying ||
      odometry_[i].empty()) {
    return;
  }
  // The agent's first `flying` state: it holds at its start, its position in its own frame
  // (px4_control.cc); this odometry beside it places the frame here the same way.
  first_flying_s_[i] = now;
  frames_[i] = runtime::Px4LocalFrame{st.position_m - runtime::nedToEnu(odometry_[i].back().p)};
}

Px4Recorder::~Px4Recorder() { stop(); }

void Px4Recorder::start() {
  thread_ = std::thread([this] { run(); });
}

void Px4Recorder::stop() {
  quit_.store(true);
  if (thread_.joinable()) thread_.join();
}

void Px4Recorder::run() {
  while (!quit_.load()) {
    const double now = clock_();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (std::size_t i = 0; i < starts_.size(); ++i) {
        impl_->odometry[i]->takeEach<px4_msgs_msg_dds__VehicleOdometry_>(
            [&](const px4_msgs_msg_dds__VehicleOdometry_& m, const dds_sample_info_t&) {
              const runtime::Px4Odometry o = decodeOdometry(m, now);
              odometry_[i].push_back({now, o.position_ned, o.velocity_ned});
            });
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

runtime::StateResampler Px4Recorder::flight(const std::vector<double>& land_start_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  runtime::StateResampler r(starts_);
  for (std::size_t i = 0; i < starts_.size(); ++i) {
    const double from = first_flying_s_[i];
    if (from < 0.0) continue;
    const double to = i < land_start_s.size() && land_start_s[i] >= 0.0 ? land_start_s[i] : 1e300;
    for (const Sample& s : odometry_[i]) {
      if (s.t_s >= from && s.t_s <= to) {
        r.add(static_cast<int>(i), s.t_s, frames_[i]->toWorld(s.p), runtime::nedToEnu(s.v));
      }
    }
  }
  return r;
}

double Px4Recorder::allFlyingSinceS() const {
  std::lock_guard<std::mutex> lock(mutex_);
  double last = 0.0;
  for (double t : first_flying_s_) {
    if (t < 0.0) return -1.0;
    last = std::max(last, t);
  }
  return last;
}

std::vector<std::size_t> Px4Recorder::samples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::size_t> n;
  for (const auto& o : odometry_) n.push_back(o.size());
  return n;
}

}  // namespace swarmplan::dds
