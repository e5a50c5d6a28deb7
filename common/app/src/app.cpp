#include "teleop/app/app.hpp"

#include <unistd.h>

#include <cstdio>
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

std::string instance_name(const CommonOptions& options, const std::string& component) {
  if (!options.name.empty()) return options.name;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) return component + "@local";
  return component + "@" + host;
}

int run(CLI::App& cli, int argc, char** argv, const std::string& component,
        const CommonOptions& options, const std::function<int()>& body) {
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "[%s] error: %s (see --help)\n", component.c_str(), e.what());
    return kExitConfigError;
  }
  log::configure(component, options.verbose ? log::Level::kDebug : log::Level::kInfo);
  install_shutdown_handlers();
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

}  // namespace teleop::app
