#pragma once
// bighad's DDS side: one participant, the readers of requests, cancels, maps and peers' statuses,
// the writers of solutions, statuses and the daemon's own status, the map store and the session pool.
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "config.pb.h"

namespace bigha::service {

struct DaemonOptions {
  DaemonConfig config;
  int domain_id = 0;
  std::string config_dir;     // folder of the configuration file, for relative map and vehicle profile paths
  std::string config_source = "the configuration";  // names it in messages: its path, or "<embedded default>"
  std::string udp_interface;  // empty: 127.0.0.1
  std::string security_dir;   // secure mode (DDS Security) with the files in this folder; empty: off
};

class Daemon {
 public:
  // Loads the built-in maps and the vehicle profiles and joins the DDS domain. Throws
  // std::runtime_error naming what failed (ConfigError for a bad vehicle profile).
  explicit Daemon(DaemonOptions options);
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // Ends every request as ABORTED with `message`, then leaves the domain. Idempotent.
  void shutdown(const std::string& message);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bigha::service
