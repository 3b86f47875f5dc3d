#include "child_daemon.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace bigha::support {

ChildDaemon::ChildDaemon(const std::string& binary, const std::string& config_text, int domain_id,
                         const std::string& tmp_prefix, const std::vector<std::string>& extra_args) {
  std::string tmpl = "/tmp/" + tmp_prefix + "_XXXXXX";
  if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp " + tmpl + " failed");
  dir_ = tmpl;
  std::vector<std::string> args = {binary};
  if (!config_text.empty()) {
    const std::string config = dir_ + "/bighad.pbtxt";
    std::ofstream(config) << config_text;
    args.insert(args.end(), {"--config", config});
  }
  args.insert(args.end(), {"--domain-id", std::to_string(domain_id)});
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  const std::string log = dir_ + "/bighad.log";
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // A tool killed without running its destructors must not leave its daemon behind.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    FILE* f = std::fopen(log.c_str(), "w");
    if (f != nullptr) {
      dup2(fileno(f), STDOUT_FILENO);
      dup2(fileno(f), STDERR_FILENO);
    }
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    std::perror(("execv " + binary).c_str());
    _exit(127);
  }
}

ChildDaemon::~ChildDaemon() { kill_hard(); }

void ChildDaemon::kill_hard() {
  if (pid_ <= 0) return;
  kill(pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  exit_status_ = status;
  pid_ = -1;
}

bool ChildDaemon::alive() {
  if (pid_ <= 0) return false;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) {
    exit_status_ = status;
    pid_ = -1;
    return false;
  }
  return true;
}

int ChildDaemon::wait_exit(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (alive() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (pid_ > 0 || !exit_status_) return -1;
  return WIFEXITED(*exit_status_) ? WEXITSTATUS(*exit_status_) : 128 + WTERMSIG(*exit_status_);
}

int ChildDaemon::terminate(std::chrono::milliseconds timeout) {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    if (const int status = wait_exit(timeout); status != -1 || pid_ <= 0) return status;
    kill_hard();
    return -1;
  }
  if (!exit_status_) return -1;
  return WIFEXITED(*exit_status_) ? WEXITSTATUS(*exit_status_) : 128 + WTERMSIG(*exit_status_);
}

std::string ChildDaemon::log() const {
  std::ifstream in(dir_ + "/bighad.log");
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void ChildDaemon::remove_files() {
  std::remove((dir_ + "/bighad.pbtxt").c_str());
  std::remove((dir_ + "/bighad.log").c_str());
  rmdir(dir_.c_str());
}

}  // namespace bigha::support
