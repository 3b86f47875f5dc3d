// bigha: the command-line planner. `bigha plan` plans offline (in-process) or through a running
// bighad (--daemon); `bigha map publish` and `bigha status` talk to the daemon.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "bigha/cli_support/app.hpp"
#include "events.hpp"
#include "plan_args.hpp"
#include "plan_offline.hpp"
#ifdef BIGHA_WITH_DAEMON_CLIENT
#include "cli_daemon.hpp"
#endif

int main(int argc, char** argv) {
  using namespace bigha::cli;
  CLI::App app{"bigha: plans kinodynamic paths with Bi-IGHA*, in-process or through a running bighad", "bigha"};
  bigha::cli_support::set_common_options(app);
  app.require_subcommand(1);
  app.footer(kExitStatusHelp);
  PlanArgs plan_args;
  CLI::App* plan = app.add_subcommand("plan", "plan a path (offline, or through bighad with --daemon)");
  add_plan_options(*plan, plan_args);
#ifdef BIGHA_WITH_DAEMON_CLIENT
  DaemonCommands daemon_commands;
  add_daemon_commands(app, daemon_commands);
#endif
  // A mistake on a --json command line is an error event too; the words tell before parsing does.
  const std::vector<std::string> words(argv + 1, argv + argc);
  const bool json = std::find(words.begin(), words.end(), "--json") != words.end();
  if (auto status = bigha::cli_support::parse(app, words, kExitUsage,
                                              [&](const std::string& m) { fail(json, kExitUsage, m); })) {
    return *status;
  }
  try {
    if (plan->parsed()) {
      finish_plan_args(plan_args);
      if (!plan_args.daemon) return run_offline_plan(std::move(plan_args));
#ifdef BIGHA_WITH_DAEMON_CLIENT
      return run_daemon_plan(std::move(plan_args));
#else
      return fail(json, kExitUsage, "--daemon: this build has no DDS client (configure with -DBIGHA_BUILD_SERVICE=ON)");
#endif
    }
#ifdef BIGHA_WITH_DAEMON_CLIENT
    return run_daemon_command(daemon_commands);
#else
    return kExitUsage;
#endif
  } catch (const UsageError& e) {
    return fail(json, kExitUsage, e.what());
  } catch (const std::exception& e) {
    return fail(json, kExitInput, e.what());
  }
}
