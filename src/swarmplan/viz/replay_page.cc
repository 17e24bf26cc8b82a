#include "swarmplan/viz/replay_page.h"

#include <fmt/format.h>

#include <cctype>

namespace swarmplan::viz {
namespace {

/// JSON: every '<' (only ever inside strings) as \u003c, so nothing in the data can end the
/// script element or open a comment.
std::string escapeJson(std::string_view json) {
  std::string out;
  out.reserve(json.size());
  for (const char c : json) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out.push_back(c);
    }
  }
  return out;
}

/// Script: "</script" (any case) as "<\/script", which means the same in JS strings, regular
/// expressions and comments (where alone a bundle can hold it).
std::string escapeScript(std::string_view js) {
  std::string out;
  out.reserve(js.size());
  for (std::size_t i = 0; i < js.size(); ++i) {
    out.push_back(js[i]);
    if (js[i] == '<' && i + 7 < js.size() && js[i + 1] == '/') {
      std::string word(js.substr(i + 2, 6));
      for (char& ch : word) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (word == "script") out.push_back('\\');
    }
  }
  return out;
}

std::string escapeHtml(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

}  // namespace

std::string replayPageHtml(const nlohmann::json& data, std::string_view script_js) {
  const auto& run = data.at("run");
  const std::string title =
      fmt::format("swarmplan replay: {} ({}, {} drones)", run.value("scenario", "run"),
                  run.value("mode", "?"), run.value("num_agents", 0));
  const std::string json =
      escapeJson(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<title>{}</title>\n</head>\n<body>\n"
      "<script id=\"replay-data\" type=\"application/json\">{}</script>\n"
      "<script>{}</script>\n</body>\n</html>\n",
      escapeHtml(title), json, escapeScript(script_js));
}

}  // namespace swarmplan::viz
