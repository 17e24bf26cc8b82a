// Reading a scenario section through a parameter table (common/params.h): every row's key is
// read with the struct's current value as its fallback, typed and range-checked by the row.
#pragma once

#include <fmt/format.h>

#include <string>

#include "swarmplan/common/params.h"
#include "swarmplan/config/yaml_reader.h"

namespace swarmplan::config {

/// Reads row `p` of a section into `out` (absent: unchanged).
template <typename T>
void readParam(YamlReader& r, const Param<T>& p, T& out) {
  switch (p.kind) {
    case ParamKind::kNumber: {
      double& v = p.number(out);
      if (r.has(p.name))
        v = r.getDouble(p.name, v / p.scale, p.lo, p.hi) * p.scale;
      else
        (void)r.node(p.name);
      return;
    }
    case ParamKind::kOptionalNumber:
      if (r.has(p.name))
        p.optional_number(out) = r.getOptionalDouble(p.name, p.lo, p.hi);
      else
        (void)r.node(p.name);
      return;
    case ParamKind::kInteger: {
      int& v = p.integer(out);
      v = r.getInt(p.name, v, static_cast<int>(p.lo), static_cast<int>(p.hi));
      return;
    }
    case ParamKind::kSeed: {
      std::uint64_t& v = p.seed(out);
      v = r.getSeed(p.name, v);
      return;
    }
    case ParamKind::kSwitch: {
      bool& v = p.on(out);
      const std::string text =
          r.getChoice(p.name, v ? "on" : "off", {"on", "off", "true", "false"});
      v = text == "on" || text == "true";
      return;
    }
    case ParamKind::kChoice: {
      const std::string text =
          r.getChoice(p.name, p.names(out).at(0), {p.choices.begin(), p.choices.end()});
      p.set_names(out, {text});
      return;
    }
    case ParamKind::kChoiceList:
      if (r.has(p.name))
        p.set_names(out, r.getNameList(p.name, p.choices));
      else
        (void)r.node(p.name);
      return;
  }
}

/// Reads every row of `table` from `r` into `out`.
template <typename T>
void readTable(YamlReader& r, const ParamTable<T>& table, T& out) {
  for (const Param<T>& p : table.rows()) readParam(r, p, out);
}

}  // namespace swarmplan::config
