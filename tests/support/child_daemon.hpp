#pragma once
// A bighad child process for tools that drive a daemon of their own (bigha-soak, bigha-closed-loop):
// its configuration and log live in a fresh temporary folder; stdout and stderr go to the log.
// Unlike tests/integration/daemon_process.hpp it needs no GoogleTest and takes the binary, the
// domain and the configuration as arguments.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace bigha::support {

class ChildDaemon {
 public:
  // Writes `config_text` (protobuf text format; empty: none, bighad runs on its embedded default) to
  // /tmp/<tmp_prefix>_XXXXXX/bighad.pbtxt and starts `binary [--config FILE] --domain-id N
  // [extra_args...]`. The child gets SIGTERM when this process dies, however it dies.
  // Throws std::runtime_error when the folder or the process cannot be made.
  ChildDaemon(const std::string& binary, const std::string& config_text, int domain_id, const std::string& tmp_prefix,
              const std::vector<std::string>& extra_args = {});
  ~ChildDaemon();  // SIGKILL if it still runs; the folder stays unless remove_files() was called
  ChildDaemon(const ChildDaemon&) = delete;
  ChildDaemon& operator=(const ChildDaemon&) = delete;

  pid_t pid() const { return pid_; }
  // True while it runs; once it exited, records how.
  bool alive();
  // SIGTERM, then waits up to `timeout` (SIGKILL after it); returns the exit code (128 + signal when
  // killed by one), or -1 when it had to be killed or its exit was not seen.
  int terminate(std::chrono::milliseconds timeout);
  // Waits up to `timeout` for it to exit on its own; returns the exit code as terminate() does, or -1
  // when it still runs.
  int wait_exit(std::chrono::milliseconds timeout);
  // SIGKILL (a crash): no goodbye on DDS, shared memory segments left behind.
  void kill_hard();
  std::string log() const;
  const std::string& dir() const { return dir_; }
  // Deletes the configuration, the log and the folder.
  void remove_files();

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_status_;
  std::string dir_;
};

}  // namespace bigha::support
