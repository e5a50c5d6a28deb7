#include "teleop/core/error.hpp"

#include <utility>

namespace teleop {

ConfigError::ConfigError(std::string file, std::string key, std::string value,
                         std::string expected)
    : Error(file + ": " + key + ": got " + std::move(value) + ", expected " +
            std::move(expected)),
      file_(std::move(file)),
      key_(std::move(key)) {}

ConfigError::ConfigError(std::string file, std::string message)
    : Error(file + ": " + std::move(message)), file_(std::move(file)) {}

InputError::InputError(std::string file, std::size_t line, const std::string& what)
    : Error(file + ":" + std::to_string(line) + ": " + what), file_(std::move(file)), line_(line) {}

}  // namespace teleop
