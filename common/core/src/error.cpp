#include "teleop/core/error.hpp"

#include <utility>

namespace teleop {

ConfigError::ConfigError(std::string file, std::string key, std::string value,
                         std::string expected)
    : Error(file + ": " + key + ": got " + value + ", expected " + expected),
      file_(std::move(file)),
      key_(std::move(key)) {}

ConfigError::ConfigError(std::string file, std::string message)
    : Error(file + ": " + message), file_(std::move(file)) {}

}  // namespace teleop
