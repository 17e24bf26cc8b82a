// Misuse checks: throw std::invalid_argument with the offending values in the message.
#pragma once

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace swarmplan {

/// Thrown on API misuse (a precondition violated by the caller).
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace swarmplan

/// SP_CHECK(cond, "fmt {}", args...) throws swarmplan::UsageError naming file:line and values.
#define SP_CHECK(cond, ...)                                                                  \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      throw ::swarmplan::UsageError(fmt::format("{}:{}: check '{}' failed: {}", __FILE__,    \
                                                __LINE__, #cond, fmt::format(__VA_ARGS__))); \
    }                                                                                        \
  } while (false)
