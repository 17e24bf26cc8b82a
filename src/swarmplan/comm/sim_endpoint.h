// One agent's view of a SimNetwork as a Transport: publish() broadcasts from this agent,
// poll() pops what is due for it. Several endpoints share one network; don't also call the
// network's global popDue() then, or it will take the endpoints' messages.
#pragma once

#include <optional>
#include <vector>

#include "swarmplan/comm/sim_network.h"
#include "swarmplan/comm/transport.h"

namespace swarmplan::comm {

template <class Payload>
class SimEndpoint final : public Transport<Payload> {
 public:
  /// Registers `self` on `network` unless it already is. The network must outlive the endpoint.
  SimEndpoint(SimNetwork<Payload>& network, AgentId self) : network_(&network), self_(self) {
    if (!network_->hasAgent(self_)) network_->addAgent(self_);
  }

  [[nodiscard]] AgentId self() const { return self_; }

  void publish(TimeS now_s, const Payload& payload) override {
    network_->send(self_, now_s, payload);
  }
  std::vector<Payload> poll(TimeS now_s) override {
    std::vector<Payload> out;
    for (auto& d : network_->popDueFor(self_, now_s)) out.push_back(std::move(d.payload));
    return out;
  }
  /// When the next message for this agent arrives, if one is queued (for event loops).
  [[nodiscard]] std::optional<TimeS> nextDeliveryTime() const {
    return network_->nextDeliveryTimeFor(self_);
  }

 private:
  SimNetwork<Payload>* network_;
  AgentId self_;
};

}  // namespace swarmplan::comm
