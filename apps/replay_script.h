// The replay page's script (viewer/src bundled with three.js by viewer/build.mjs), embedded at
// build time into the generated replay_script.cc.
#pragma once

#include <string_view>

namespace swarmplan::apps {

[[nodiscard]] std::string_view replayScript();

}  // namespace swarmplan::apps
