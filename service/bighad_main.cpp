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

#include "bigha/wire/participant.hpp"
#include "config_loader.hpp"
#include "daemon.hpp"
#include "signals.hpp"

namespace {

const char* kUsage =
    "usage: bighad [--config FILE] [--domain-id N] [--log-level LEVEL] [--name NAME] [--pool POOL]\n"
    "              [--security DIR] [--check-config] [--print-default-config]\n"
    "\n"
    "Serves Bi-IGHA* planning requests over DDS until SIGINT or SIGTERM.\n"
    "  --config FILE          daemon configuration (protobuf text, see configs/bighad.pbtxt);\n"
    "                         without it the embedded default is used\n"
    "  --domain-id N          DDS domain 0..232 (default $BIGHA_DOMAIN_ID, else 0)\n"
    "  --log-level LEVEL      trace|debug|info|warn|error|critical|off (overrides the configuration)\n"
    "  --name NAME, --pool P  override the configuration's daemon name and pool\n"
    "  --security DIR         secure mode (DDS Security): authenticate with DIR/cert.pem and key.pem under\n"
    "                         DIR/identity_ca.pem, enforce DIR/governance.p7s and permissions.p7s (signed by\n"
    "                         DIR/permissions_ca.pem), encrypt everything; only clients with certificates of\n"
    "                         the same identity CA are served (scripts/make_security_ca.sh makes a test set)\n"
    "  --check-config         validate the configuration and exit\n"
    "  --print-default-config print the embedded configuration and exit\n"
    "Environment: BIGHA_DDS_INTERFACE=ADDR lets DDS use that interface instead of 127.0.0.1 (containers).\n";

struct Args {
  std::optional<std::string> config_path;
  std::optional<int> domain_id;
  std::optional<std::string> log_level, name, pool, security_dir;
  bool check_only = false;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Args parse_args(int argc, char** argv) {
  Args a;
  std::vector<std::string> words(argv + 1, argv + argc);
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= words.size()) throw UsageError(w + " needs a value");
      return words[++i];
    };
    if (w == "--help" || w == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else if (w == "--print-default-config") {
      std::cout << bigha::service::default_config_text();
      std::exit(0);
    } else if (w == "--config") {
      a.config_path = value();
    } else if (w == "--domain-id") {
      try {
        a.domain_id = bigha::wire::parse_domain_id(value());
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--domain-id: ") + e.what());
      }
    } else if (w == "--log-level") {
      a.log_level = value();
    } else if (w == "--name") {
      a.name = value();
    } else if (w == "--pool") {
      a.pool = value();
    } else if (w == "--security") {
      a.security_dir = value();
      if (a.security_dir->empty()) throw UsageError("--security needs a folder");
    } else if (w == "--check-config") {
      a.check_only = true;
    } else {
      throw UsageError("unknown argument '" + w + "'");
    }
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace bigha::service;
  Args args;
  DaemonOptions options;
  try {
    args = parse_args(argc, argv);
    options.config = args.config_path ? load_config_file(*args.config_path) : parse_config(default_config_text(), "<embedded default>");
    if (args.name) options.config.set_name(*args.name);
    if (args.pool) options.config.set_pool(*args.pool);
    if (args.log_level) options.config.set_log_level(*args.log_level);
    validate_config(options.config, args.config_path ? *args.config_path : "<embedded default>");
    options.domain_id = args.domain_id ? *args.domain_id : bigha::wire::domain_id_from_env(0);
    if (args.config_path) options.config_dir = std::filesystem::absolute(*args.config_path).parent_path().string();
    if (args.security_dir) {
      std::filesystem::path dir = std::filesystem::absolute(*args.security_dir).lexically_normal();
      if (!dir.has_filename()) dir = dir.parent_path();  // "certs/" -> ".../certs"
      options.security_dir = dir.string();
    }
    if (const char* iface = std::getenv("BIGHA_DDS_INTERFACE"); iface != nullptr && *iface != '\0') {
      options.udp_interface = iface;
    }
  } catch (const UsageError& e) {
    std::cerr << "bighad: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "bighad: " << e.what() << "\n";
    return 2;
  }
  if (args.check_only) {
    std::cout << "bighad: configuration OK\n";
    return 0;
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
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
  return 0;
}
