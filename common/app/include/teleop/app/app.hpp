#pragma once
// The common command line of every executable (docs/interfaces.md) and the
// main() wrapper that turns exceptions into one clear line and an exit code.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace teleop::app {

/// Exit codes shared by every executable.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,      // a runtime failure (a resource could not be made, a peer died)
  kExitConfigError = 2,  // bad configuration or command line: nothing was started
};

struct CommonOptions {
  std::string config;    // --config FILE (YAML); empty: built-in defaults
  std::string qos;       // --qos FILE (Fast DDS XML profiles); empty: built-in default.xml
  int domain = 0;        // --domain N
  std::string name;      // --name: instance name in Header.source; default "<component>@<host>"
  bool verbose = false;  // --verbose: debug logs
};

/// Adds --config, --qos, --domain, --name and --verbose to `cli`.
void add_common_options(CLI::App& cli, CommonOptions& options);

/// "<component>@<hostname>" unless --name was given.
std::string instance_name(const CommonOptions& options, const std::string& component);

/// Makes every floating-point option of `cli` (and of its subcommands) refuse NaN and the
/// infinities (also "1e999", which reads as one), with "--OPT: got VALUE, expected a finite
/// number in [LO - HI]". run() calls it before parsing, so every executable's options get it.
void refuse_non_finite(CLI::App& cli);

/// Runs `body` after parsing `cli` (every floating-point option refusing non-finite values):
/// installs the SIGINT/SIGTERM handlers, configures logging with `component` as the tag, and maps
/// exceptions to exit codes: teleop::ConfigError and command-line errors to kExitConfigError,
/// everything else to kExitFailure, each reported as one line on stderr. A signal that arrives
/// before `body` first polls the shutdown flag (teleop/core/shutdown.hpp) ends the process at once
/// with `exit_code_if_stopped_early`: kExitOk for the components (stopped on request; nothing was
/// commanded yet), kExitFailure for the offline tools (their output was not written).
int run(CLI::App& cli, int argc, char** argv, const std::string& component,
        const CommonOptions& options, int exit_code_if_stopped_early,
        const std::function<int()>& body);
/// run() with exit_code_if_stopped_early = kExitOk.
int run(CLI::App& cli, int argc, char** argv, const std::string& component,
        const CommonOptions& options, const std::function<int()>& body);

}  // namespace teleop::app
