// The self-contained replay page of `swarmplan view`: one HTML file holding the replay data
// (viz::loadReplayData) and the viewer script (three.js and the viewer, bundled from viewer/).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace swarmplan::viz {

/// The page: `data` as a JSON script element, then `script_js`. Both are escaped so that no
/// "</script" inside them can close their element.
[[nodiscard]] std::string replayPageHtml(const nlohmann::json& data, std::string_view script_js);

}  // namespace swarmplan::viz
