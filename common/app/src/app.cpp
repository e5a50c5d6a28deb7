#include "teleop/app/app.hpp"
#include "teleop/app/host.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "teleop/core/error.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"

namespace teleop::app {

void add_common_options(CLI::App& cli, CommonOptions& options) {
  cli.add_option("--config", options.config, "YAML configuration file (default: built-in)");
  cli.add_option("--qos", options.qos,
                 "Fast DDS XML profiles file (default: the built-in config/qos/default.xml)");
  cli.add_option("--domain", options.domain, "DDS domain id")
      ->default_val(0)
      ->check(CLI::Range(0, 232));
  cli.add_option("--name", options.name,
                 "instance name published in Header.source (default: component@host)");
  cli.add_flag("--verbose", options.verbose, "log debug messages");
}

std::string hostname(const std::string& fallback) {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) return fallback;
  return host;
}

std::string instance_name(const CommonOptions& options, const std::string& component) {
  if (!options.name.empty()) return options.name;
  return component + "@" + hostname("local");
}

namespace {

/// What an option's validators accept, read from its type description: CLI11 writes
/// "FLOAT:FLOAT in [1 - 5000]", "FLOAT:NONNEGATIVE", "FLOAT:POSITIVE".
std::string accepted_range(const CLI::Option& option) {
  std::string range;
  std::string rest = option.get_type_name();
  const auto colon = rest.find(':');
  rest = colon == std::string::npos ? "" : rest.substr(colon + 1);
  while (!rest.empty()) {
    const auto next = rest.find(':');
    const std::string part = rest.substr(0, next);
    rest = next == std::string::npos ? "" : rest.substr(next + 1);
    if (part.rfind("FLOAT in ", 0) == 0) {
      range += " in " + part.substr(9);
    } else if (part == "NONNEGATIVE") {
      range += " >= 0";
    } else if (part == "POSITIVE") {
      range += " > 0";
    }
  }
  return range;
}

}  // namespace

void refuse_non_finite(CLI::App& cli) {
  for (CLI::Option* option : cli.get_options()) {
    if (option->get_type_name().rfind("FLOAT", 0) != 0) continue;
    const std::string expected = "expected a finite number" + accepted_range(*option);
    // transform() puts the check first: CLI11's Range and NonNegativeNumber compare with <
    // and >, which NaN passes.
    option->transform(CLI::Validator(
        [expected](std::string& value) -> std::string {
          const char* begin = value.c_str();
          char* end = nullptr;
          const double v = std::strtod(begin, &end);
          if (end == begin) return {};  // not a number: the option's own conversion says so
          if (std::isfinite(v)) return {};
          return "got " + value + ", " + expected;
        },
        ""));
  }
  for (CLI::App* sub : cli.get_subcommands({})) refuse_non_finite(*sub);
}

int run(CLI::App& cli, int argc, char** argv, const std::string& component,
        const CommonOptions& options, int exit_code_if_stopped_early,
        const std::function<int()>& body) {
  refuse_non_finite(cli);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::Success&) {  // an option that did its work and ends the run (--print-config)
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "[%s] error: %s (see --help)\n", component.c_str(), e.what());
    return kExitConfigError;
  }
  log::configure(component, options.verbose ? log::Level::kDebug : log::Level::kInfo);
  install_shutdown_handlers(component.c_str(), exit_code_if_stopped_early);
  try {
    return body();
  } catch (const ConfigError& e) {
    log::error("config: ", e.what());
    return kExitConfigError;
  } catch (const std::exception& e) {
    log::error(e.what());
    return kExitFailure;
  }
}

int run(CLI::App& cli, int argc, char** argv, const std::string& component,
        const CommonOptions& options, const std::function<int()>& body) {
  return run(cli, argc, argv, component, options, kExitOk, body);
}

}  // namespace teleop::app
