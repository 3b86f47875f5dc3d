#pragma once
// What the project's tools read of another process (the soak and bigha_service_bench watch bighad).
#include <sys/types.h>

#include <fstream>
#include <string>

namespace bigha::cli_support {

// Resident set size of a process in KiB (VmRSS of /proc/PID/status); -1 when it cannot be read.
inline long rss_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

}  // namespace bigha::cli_support
