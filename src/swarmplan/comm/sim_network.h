// Simulated network between agents, generic over the message payload. Clock-free: every call
// takes the time it happens at.
//
// - send(from, t, payload) broadcasts to every other registered agent; send(from, to, t, payload)
//   is unicast. Each copy (one per directed link) is lost or delayed independently, drawing from
//   that link's own random stream, seeded by linkSeed(seed, from, to): the same seed gives the
//   same deliveries on a link however much the other links are used.
// - FIFO per link (default on; real DDS reliable keeps order): a copy is never delivered before
//   an earlier copy on the same link, delivery = max(t + sampled delay, previous delivery).
// - Deliveries queue by (delivery time, send order); popDue(now) returns every copy due at or
//   before `now` in that order, nextDeliveryTime() drives an event loop.
// - A sender's send times must not decrease; together with FIFO this keeps every delay within
//   maxPossibleDelayS().
// - Radio range (SimNetworkOptions::range_m, default unlimited): a copy is sent only to agents
//   within range_m of the sender at the send time (positions from setPositions(), found through
//   a grid, common/spatial_grid.h); the others get nothing and their links are never created,
//   so with many agents each one's links are those to its neighbours. A copy out of range draws
//   nothing from any link stream: the links in range see what they would see without a range.
// Payloads are copied once per recipient: use a shared_ptr<const T> payload for large messages.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "swarmplan/comm/link_model.h"
#include "swarmplan/common/check.h"
#include "swarmplan/common/rng.h"
#include "swarmplan/common/spatial_grid.h"
#include "swarmplan/common/types.h"

namespace swarmplan::comm {

struct SimNetworkOptions {
  LinkModel default_link;     // used by every link without an override
  std::uint64_t seed = 1;     // root of all link streams
  bool fifo_per_link = true;  // never reorder copies on one link
  /// Radio range: copies reach only agents this close to the sender when sent (metres, centre
  /// to centre); infinity: every agent. A finite range needs setPositions() before each send.
  double range_m = std::numeric_limits<double>::infinity();
};

/// One message copy on its way from `from` to `to`.
template <class Payload>
struct Delivery {
  AgentId from = 0;
  AgentId to = 0;
  TimeS send_time_s = 0.0;
  TimeS delivery_time_s = 0.0;
  std::uint64_t sequence = 0;  // order in which copies were queued (tie-break of equal times)
  Payload payload{};
};

/// Counters of one directed link. sent = delivered + dropped + still in flight.
struct LinkStats {
  std::uint64_t sent = 0;
  std::uint64_t delivered = 0;
  std::uint64_t dropped = 0;
  double max_delay_s = 0.0;  // largest delivery - send time among delivered copies
};

/// Network-wide counters (copies, not send() calls, except `messages`).
struct NetworkStats {
  std::uint64_t messages = 0;  // send() calls
  std::uint64_t sent = 0;
  std::uint64_t delivered = 0;
  std::uint64_t dropped = 0;
  double max_delay_s = 0.0;
  std::uint64_t out_of_range = 0;  // copies not sent: the receiver was beyond the radio range
};

template <class Payload>
class SimNetwork {
 public:
  using DeliveryT = Delivery<Payload>;

  explicit SimNetwork(const SimNetworkOptions& options = {})
      : options_(options), grid_(limitedRange() ? options.range_m : 1.0) {
    options_.default_link.validate();
    SP_CHECK(options_.range_m > 0.0, "radio range {} m must be > 0", options_.range_m);
  }

  /// True when the radio range is finite.
  [[nodiscard]] bool limitedRange() const { return std::isfinite(options_.range_m); }
  /// Every registered agent's position now (positions[k] is that of agents()[k]), for the radio
  /// range. Sends until the next call use them.
  void setPositions(std::span<const Vec3> positions) {
    SP_CHECK(positions.size() == agents_.size(), "{} positions for {} agents", positions.size(),
             agents_.size());
    positions_.assign(positions.begin(), positions.end());
    grid_dirty_ = true;
  }

  [[nodiscard]] const SimNetworkOptions& options() const { return options_; }

  /// Registers an agent. Throws UsageError for a negative or duplicate id.
  void addAgent(AgentId id) {
    SP_CHECK(id >= 0, "agent id must be >= 0, got {}", id);
    SP_CHECK(!hasAgent(id), "agent {} is already registered", id);
    agents_.insert(std::upper_bound(agents_.begin(), agents_.end(), id), id);
    inboxes_.emplace(id, Inbox{});
    received_.emplace(id, Received{});
    positions_.clear();  // setPositions() again: one position per agent
  }
  [[nodiscard]] bool hasAgent(AgentId id) const {
    return std::binary_search(agents_.begin(), agents_.end(), id);
  }
  /// Registered agents, ascending.
  [[nodiscard]] const std::vector<AgentId>& agents() const { return agents_; }

  /// Overrides the model of the directed link from -> to (both need not be registered yet).
  void setLinkModel(AgentId from, AgentId to, const LinkModel& model) {
    SP_CHECK(from != to, "a link needs two different agents, got {} -> {}", from, to);
    model.validate();
    overrides_[{from, to}] = model;
  }
  [[nodiscard]] const LinkModel& linkModel(AgentId from, AgentId to) const {
    const auto it = overrides_.find({from, to});
    return it == overrides_.end() ? options_.default_link : it->second;
  }
  /// Upper bound of every delivery delay over all links (default model and overrides).
  [[nodiscard]] double maxPossibleDelayS() const {
    double d = options_.default_link.maxDelayS();
    for (const auto& [link, model] : overrides_) d = std::max(d, model.maxDelayS());
    return d;
  }

  /// Lower bound of every delivery delay over all links (the fixed delays: jitter only adds and
  /// FIFO only postpones). When it is > 0, no copy sent at t is due at t.
  [[nodiscard]] double minPossibleDelayS() const {
    double d = options_.default_link.fixed_delay_s;
    for (const auto& [link, model] : overrides_) d = std::min(d, model.fixed_delay_s);
    return d;
  }

  /// Broadcast to every other registered agent; returns the number of copies queued (not lost).
  std::size_t send(AgentId from, TimeS t_send_s, const Payload& payload) {
    checkSend(from, t_send_s);
    ++stats_.messages;
    std::size_t queued = 0;
    if (limitedRange()) {
      // The agents in range, in ascending id order as without a range.
      const std::size_t k_from = indexOf(from);
      buildGrid();
      in_range_.clear();
      grid_.queryRadius(positions_[k_from], options_.range_m, [&](int k) {
        if (inRange(k_from, static_cast<std::size_t>(k))) in_range_.push_back(k);
      });
      std::sort(in_range_.begin(), in_range_.end());
      stats_.out_of_range += agents_.size() - 1 - in_range_.size();
      for (const int k : in_range_) {
        if (transmit(from, agents_[static_cast<std::size_t>(k)], t_send_s, payload)) ++queued;
      }
      return queued;
    }
    for (const AgentId to : agents_) {
      if (to != from && transmit(from, to, t_send_s, payload)) ++queued;
    }
    return queued;
  }
  /// Unicast; returns false if the copy was lost.
  bool send(AgentId from, AgentId to, TimeS t_send_s, const Payload& payload) {
    checkSend(from, t_send_s);
    SP_CHECK(hasAgent(to), "receiver {} is not registered", to);
    SP_CHECK(from != to, "agent {} cannot send to itself", from);
    ++stats_.messages;
    if (limitedRange() && !inRange(indexOf(from), indexOf(to))) {
      ++stats_.out_of_range;
      return false;
    }
    return transmit(from, to, t_send_s, payload);
  }

  /// Every copy due at or before now_s, ordered by (delivery time, send order).
  std::vector<DeliveryT> popDue(TimeS now_s) {
    std::vector<DeliveryT> out;
    for (auto& [id, inbox] : inboxes_) drain(inbox, now_s, out);
    std::sort(out.begin(), out.end(),
              [](const DeliveryT& a, const DeliveryT& b) { return Later{}(b, a); });
    return out;
  }
  /// The copies due at or before now_s addressed to `to`, in the same order. Calls for different
  /// receivers may run at the same time while nothing is sent (each touches only that
  /// receiver's queue, links and counters).
  std::vector<DeliveryT> popDueFor(AgentId to, TimeS now_s) {
    std::vector<DeliveryT> out;
    drain(inbox(to), now_s, out);
    return out;
  }

  /// Delivery time of the earliest queued copy, if any.
  [[nodiscard]] std::optional<TimeS> nextDeliveryTime() const {
    std::optional<TimeS> best;
    for (const auto& [id, inbox] : inboxes_) {
      if (!inbox.empty() && (!best || inbox.front().delivery_time_s < *best)) {
        best = inbox.front().delivery_time_s;
      }
    }
    return best;
  }
  [[nodiscard]] std::optional<TimeS> nextDeliveryTimeFor(AgentId to) const {
    const Inbox& box = inbox(to);
    if (box.empty()) return std::nullopt;
    return box.front().delivery_time_s;
  }
  /// Copies queued and not yet popped.
  [[nodiscard]] std::size_t inFlight() const {
    std::size_t n = 0;
    for (const auto& [id, inbox] : inboxes_) n += inbox.size();
    return n;
  }

  /// Network-wide counters (the delivered ones summed over the receivers).
  [[nodiscard]] NetworkStats stats() const {
    NetworkStats s = stats_;
    for (const auto& [id, r] : received_) {
      s.delivered += r.delivered;
      s.max_delay_s = std::max(s.max_delay_s, r.max_delay_s);
    }
    return s;
  }
  /// Counters of link from -> to (all zero if it was never used).
  [[nodiscard]] LinkStats linkStats(AgentId from, AgentId to) const {
    const auto it = links_.find({from, to});
    return it == links_.end() ? LinkStats{} : it->second.stats;
  }

 private:
  struct Later {  // heap comparator: true if a is delivered after b
    bool operator()(const DeliveryT& a, const DeliveryT& b) const {
      if (a.delivery_time_s != b.delivery_time_s) return a.delivery_time_s > b.delivery_time_s;
      return a.sequence > b.sequence;
    }
  };
  /// Binary min-heap (by Later) kept in a vector so that popped payloads can be moved out.
  using Inbox = std::vector<DeliveryT>;

  struct LinkState {
    Rng rng;
    TimeS last_delivery_s = -std::numeric_limits<double>::infinity();
    LinkStats stats;
  };

  [[nodiscard]] std::size_t indexOf(AgentId id) const {
    return static_cast<std::size_t>(std::lower_bound(agents_.begin(), agents_.end(), id) -
                                    agents_.begin());
  }
  /// Receiver k within range of sender k_from (and not the sender itself).
  [[nodiscard]] bool inRange(std::size_t k_from, std::size_t k) const {
    SP_CHECK(positions_.size() == agents_.size(), "a radio range needs setPositions() first");
    return k != k_from &&
           (positions_[k] - positions_[k_from]).squaredNorm() <= options_.range_m * options_.range_m;
  }
  void buildGrid() {
    SP_CHECK(positions_.size() == agents_.size(), "a radio range needs setPositions() first");
    if (!grid_dirty_) return;
    grid_.build(positions_);
    grid_dirty_ = false;
  }

  void checkSend(AgentId from, TimeS t_send_s) {
    SP_CHECK(hasAgent(from), "sender {} is not registered", from);
    SP_CHECK(std::isfinite(t_send_s), "send time must be finite, got {}", t_send_s);
    auto [it, inserted] = last_send_s_.emplace(from, t_send_s);
    SP_CHECK(inserted || t_send_s >= it->second,
             "agent {} sends at t = {} s, before its previous send at {} s", from, t_send_s,
             it->second);
    it->second = t_send_s;
  }

  LinkState& link(AgentId from, AgentId to) {
    auto it = links_.find({from, to});
    if (it == links_.end()) {
      it = links_
               .emplace(std::pair{from, to},
                        LinkState{.rng = Rng(linkSeed(options_.seed, from, to)),
                                  .last_delivery_s = -std::numeric_limits<double>::infinity(),
                                  .stats = {}})
               .first;
    }
    return it->second;
  }

  bool transmit(AgentId from, AgentId to, TimeS t_send_s, const Payload& payload) {
    LinkState& l = link(from, to);
    ++l.stats.sent;
    ++stats_.sent;
    const std::optional<double> delay = sampleTransmission(linkModel(from, to), l.rng);
    if (!delay) {
      ++l.stats.dropped;
      ++stats_.dropped;
      return false;
    }
    TimeS t_deliver = t_send_s + *delay;
    if (options_.fifo_per_link) t_deliver = std::max(t_deliver, l.last_delivery_s);
    l.last_delivery_s = t_deliver;
    Inbox& box = inboxes_.at(to);
    box.push_back(DeliveryT{from, to, t_send_s, t_deliver, next_sequence_++, payload});
    std::push_heap(box.begin(), box.end(), Later{});
    return true;
  }

  void drain(Inbox& box, TimeS now_s, std::vector<DeliveryT>& out) {
    while (!box.empty() && box.front().delivery_time_s <= now_s) {
      std::pop_heap(box.begin(), box.end(), Later{});
      out.push_back(std::move(box.back()));
      box.pop_back();
      const DeliveryT& d = out.back();
      const double delay = d.delivery_time_s - d.send_time_s;
      LinkStats& ls = links_.at({d.from, d.to}).stats;
      ++ls.delivered;
      ls.max_delay_s = std::max(ls.max_delay_s, delay);
      Received& r = received_.at(d.to);
      ++r.delivered;
      r.max_delay_s = std::max(r.max_delay_s, delay);
    }
  }

  Inbox& inbox(AgentId to) {
    const auto it = inboxes_.find(to);
    SP_CHECK(it != inboxes_.end(), "agent {} is not registered", to);
    return it->second;
  }
  const Inbox& inbox(AgentId to) const {
    const auto it = inboxes_.find(to);
    SP_CHECK(it != inboxes_.end(), "agent {} is not registered", to);
    return it->second;
  }

  SimNetworkOptions options_;
  std::vector<AgentId> agents_;
  std::map<AgentId, Inbox> inboxes_;
  struct Received {  // delivery counters per receiver (popDueFor of several receivers at once)
    std::uint64_t delivered = 0;
    double max_delay_s = 0.0;
  };
  std::map<AgentId, Received> received_;
  std::map<std::pair<AgentId, AgentId>, LinkModel> overrides_;
  std::map<std::pair<AgentId, AgentId>, LinkState> links_;
  std::map<AgentId, TimeS> last_send_s_;
  std::uint64_t next_sequence_ = 0;
  NetworkStats stats_;
  std::vector<Vec3> positions_;  // by index in agents_ (radio range)
  PointGrid grid_;               // over positions_, cells of range_m
  bool grid_dirty_ = true;
  std::vector<int> in_range_;  // scratch of send()
};

}  // namespace swarmplan::comm
