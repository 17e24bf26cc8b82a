// The Cyclone DDS configuration of `swarmplan agent` / `swarmplan launch`.
#pragma once

#include <string>

namespace swarmplan::apps {

/// What ParticipantOptions::config gets for --dds-config VALUE:
///  - a path to an existing file -> "file:///abs/path" (UsageError naming it when missing);
///  - "file://...", or an XML fragment starting with '<' -> as given;
///  - empty: "" when CYCLONEDDS_URI is set (Cyclone then reads it), else configs/dds/loopback.xml
///    found from the working directory or next to the executable (build/../configs/...).
std::string resolveDdsConfig(const std::string& value);

}  // namespace swarmplan::apps
