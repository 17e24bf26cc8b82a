// The one error type of the configuration layer: names the file, the key path and what is allowed.
#pragma once

#include <stdexcept>
#include <string>

namespace swarmplan::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace swarmplan::config
