// bighad: the bigha planning daemon. `bighad --help` lists the options.
#include <signal.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "bigha/cli_support/app.hpp"
#include "bigha/wire/participant.hpp"
#include "builtin_maps.hpp"
#include "config_loader.hpp"
#include "daemon.hpp"
#include "signals.hpp"
#include "vehicle_profiles.hpp"

namespace {

// Exit statuses of bighad (also in --help and the README).
constexpr int kExitOk = 0;         // stopped by SIGINT / SIGTERM, or the configuration is fine
constexpr int kExitRuntime = 1;    // the daemon could not start or failed while serving
constexpr int kExitBadConfig = 2;  // a command-line mistake or a configuration that does not hold
const char* const kFooter =
    "Serves Bi-IGHA* planning requests over DDS until SIGINT or SIGTERM. Without --config the embedded\n"
    "default (configs/bighad.pbtxt, docs/CONFIG.md) is used.\n"
    "--security DIR: secure mode (DDS Security): authenticate with DIR/cert.pem and key.pem under\n"
    "DIR/identity_ca.pem, enforce DIR/governance.p7s and permissions.p7s (signed by DIR/permissions_ca.pem),\n"
    "encrypt everything; only clients with certificates of the same identity CA are served\n"
    "(scripts/make_security_ca.sh makes a test set).\n"
    "Environment: BIGHA_DOMAIN_ID (default domain), BIGHA_DDS_INTERFACE=ADDR lets DDS use that interface\n"
    "instead of 127.0.0.1 (containers).\n"
    "Exit status: 0 stopped by a signal (or --check-config found the configuration fine), 1 the daemon\n"
    "could not start or failed while serving, 2 a command-line mistake or a bad configuration.";

struct Args {
  std::optional<std::string> config_path;
  std::optional<int> domain_id;
  std::optional<std::string> log_level, name, pool, security_dir;
  bool check_only = false, print_default = false;
};

void add_options(CLI::App& app, Args& a) {
  namespace cs = bigha::cli_support;
  bigha::cli_support::set_common_options(app);
  app.footer(kFooter);
  app.add_option("--config", a.config_path, "daemon configuration (protobuf text, docs/CONFIG.md)");
  app.add_option("--domain-id", a.domain_id, "DDS domain (default $BIGHA_DOMAIN_ID, else 0)")->check(cs::domain_id());
  app.add_option("--log-level", a.log_level, "overrides the configuration's log_level")
      ->check(cs::one_of({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--name", a.name, "overrides the configuration's daemon name");
  app.add_option("--pool", a.pool, "overrides the configuration's pool");
  app.add_option("--security", a.security_dir, "secure mode (DDS Security) with the files in DIR (below)");
  app.add_flag("--check-config", a.check_only, "validate the configuration, build its built-in maps, load its vehicle profiles, and exit");
  app.add_flag("--print-default-config", a.print_default, "print the embedded configuration and exit");
}

// --check-config: the configuration holds, every built-in map can be built within the limits and every
// vehicle profile loads and passes its checks.
int check_config(const bigha::service::DaemonOptions& options) {
  const bigha::service::VehicleProfiles vehicles(options.config, options.config_dir, options.config_source);
  const auto maps = bigha::service::load_builtin_maps(options.config, options.config_dir);
  const uint64_t max_cells = options.config.limits().max_map_cells();
  for (const auto& m : maps) {
    const uint64_t cells = static_cast<uint64_t>(m->grid.width) * static_cast<uint64_t>(m->grid.height);
    if (max_cells > 0 && cells > max_cells) {
      throw std::runtime_error("builtin map '" + m->id + "': " + std::to_string(cells) +
                               " cells, more than limits.max_map_cells " + std::to_string(max_cells));
    }
  }
  std::cout << "bighad: configuration OK; " << maps.size() << " built-in map(s) built:";
  for (const auto& m : maps) std::cout << " " << m->id << " (" << m->grid.width << " x " << m->grid.height << " cells)";
  std::cout << "; " << vehicles.all().size() << " vehicle profile(s):";
  for (const auto& [name, profile] : vehicles.all()) std::cout << " " << name << " (" << profile.model << ")";
  std::cout << "\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace bigha::service;
  Args args;
  CLI::App app{"bighad: the bigha planning daemon", "bighad"};
  add_options(app, args);
  if (auto status = bigha::cli_support::parse(app, argc, argv, kExitBadConfig)) return *status;
  if (args.print_default) {
    std::cout << default_config_text();
    return kExitOk;
  }
  if (args.security_dir && args.security_dir->empty()) {
    std::cerr << "bighad: --security: needs a folder (see --help)\n";
    return kExitBadConfig;
  }
  DaemonOptions options;
  try {
    options.config = args.config_path ? load_config_file(*args.config_path) : parse_config(default_config_text(), "<embedded default>");
    if (args.name) options.config.set_name(*args.name);
    if (args.pool) options.config.set_pool(*args.pool);
    if (args.log_level) options.config.set_log_level(*args.log_level);
    validate_config(options.config, args.config_path ? *args.config_path : "<embedded default>");
    options.domain_id = args.domain_id ? *args.domain_id : bigha::wire::domain_id_from_env(0);
    if (args.config_path) options.config_dir = std::filesystem::absolute(*args.config_path).parent_path().string();
    options.config_source = args.config_path ? *args.config_path : "<embedded default>";
    if (args.security_dir) {
      std::filesystem::path dir = std::filesystem::absolute(*args.security_dir).lexically_normal();
      if (!dir.has_filename()) dir = dir.parent_path();  // "certs/" -> ".../certs"
      options.security_dir = dir.string();
    }
    if (const char* iface = std::getenv("BIGHA_DDS_INTERFACE"); iface != nullptr && *iface != '\0') {
      options.udp_interface = iface;
    }
  } catch (const std::exception& e) {
    std::cerr << "bighad: " << e.what() << "\n";
    return kExitBadConfig;
  }
  if (args.check_only) {
    try {
      return check_config(options);
    } catch (const std::exception& e) {
      std::cerr << "bighad: " << e.what() << "\n";
      return kExitBadConfig;
    }
  }

  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ %v");
  spdlog::set_level(spdlog::level::from_str(options.config.log_level().empty() ? "info" : options.config.log_level()));
  if (!options.udp_interface.empty() && options.udp_interface != "127.0.0.1") {
    spdlog::warn("DDS over UDP on interface {} (BIGHA_DDS_INTERFACE), not loopback only", options.udp_interface);
  }

  // Before any thread exists, so that only the main thread sees the signals.
  block_termination_signals();
  try {
    Daemon daemon(std::move(options));
    const int sig = wait_for_termination_signal();
    daemon.shutdown(std::string("the daemon received ") + (sig == SIGINT ? "SIGINT" : "SIGTERM") +
                    " and is shutting down; resend the request to another daemon or after a restart");
  } catch (const ConfigError& e) {  // a vehicle profile that does not load or hold
    spdlog::critical("{}", e.what());
    return kExitBadConfig;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return kExitRuntime;
  }
  return kExitOk;
}
