#pragma once
// The bigha subcommands that talk to bighad: `plan --daemon`, `map publish`, `status`.
#include <string>

#include <CLI/CLI.hpp>

#include "plan_args.hpp"

namespace bigha::cli {

struct MapPublishArgs {
  std::string file, id, pool, security_dir;
  double resolution_m = 0.1, timeout_s = 10.0;
  bool allow_unknown = false, json = false;
  uint64_t version = 0;
  int domain_id = -1;  // -1: $BIGHA_DOMAIN_ID, else 0
};

struct StatusArgs {
  std::string pool, security_dir;
  double timeout_s = 5.0;
  bool json = false;
  int domain_id = -1;
};

// The parsed `map publish` and `status` subcommands (null until add_daemon_commands).
struct DaemonCommands {
  CLI::App* map = nullptr;
  CLI::App* map_publish = nullptr;
  CLI::App* status = nullptr;
  MapPublishArgs publish;
  StatusArgs status_args;
};

// Adds `map publish` and `status` to the bigha app.
void add_daemon_commands(CLI::App& app, DaemonCommands& commands);

// True when the words asked for JSON output of a daemon command.
bool daemon_command_json(const DaemonCommands& commands);

// Runs whichever of `map publish` / `status` was given. Returns the exit status (plan_args.hpp).
int run_daemon_command(const DaemonCommands& commands);

// `plan --daemon`: returns 0 solved; 1 refused or failed; 3 no path within the budget; 4 no daemon.
int run_daemon_plan(PlanArgs args);

}  // namespace bigha::cli
