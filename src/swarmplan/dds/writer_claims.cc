#include "swarmplan/dds/writer_claims.h"

#include <algorithm>
#include <cstring>

namespace swarmplan::dds {

std::string guidHex(const dds_guid_t& g) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  for (const std::uint8_t b : g.v) {
    s += kHex[b >> 4];
    s += kHex[b & 0xf];
  }
  return s;
}

std::optional<dds_guid_t> WriterClaims::participantOf(dds_entity_t reader,
                                                      dds_instance_handle_t publication) {
  if (const auto it = participant_.find(publication); it != participant_.end()) return it->second;
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (ep == nullptr) return std::nullopt;  // not (yet, or no longer) matched: not cached
  const dds_guid_t key = ep->participant_key;
  dds_builtintopic_free_endpoint(ep);
  participant_.emplace(publication, key);
  return key;
}

bool WriterClaims::observe(dds_entity_t reader, dds_instance_handle_t publication, int id) {
  const std::optional<dds_guid_t> p = participantOf(reader, publication);
  if (!p) return false;
  Claim& c = claims_[id];
  const auto same = [&](const dds_guid_t& g) { return std::memcmp(g.v, p->v, sizeof g.v) == 0; };
  const auto it = std::find_if(c.seen.begin(), c.seen.end(), same);
  const std::size_t index = static_cast<std::size_t>(it - c.seen.begin());
  if (it == c.seen.end()) {  // a first claim, or a restart under a new participant
    c.seen.push_back(*p);
    if (c.seen.size() > 1) ++switches_;
    c.last = index;
    return false;
  }
  if (index == c.last) return false;
  ++switches_;  // back to a participant it had left: two claim the id at once
  c.last = index;
  const bool first = !c.contested;
  c.contested = true;
  return first;
}

}  // namespace swarmplan::dds
