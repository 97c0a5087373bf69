#include "granular_study/subprocess.hpp"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fcntl.h>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

namespace granular::study {

namespace {

volatile std::sig_atomic_t child_pid = 0;
volatile std::sig_atomic_t received = 0;

extern "C" void forward_signal(int sig) {
  received = sig;
  if (child_pid > 0) kill(pid_t(child_pid), sig);
}

// Installs the forwarding handlers for the lifetime of one child.
class SignalForwarding {
public:
  SignalForwarding() {
    struct sigaction sa {};
    sa.sa_handler = forward_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalForwarding() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

private:
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace

int run_program(const std::vector<std::string>& argv, const std::vector<std::pair<std::string, std::string>>& env,
                const std::string& log_path) {
  if (argv.empty()) throw std::invalid_argument("run_program: empty command");
  const int log = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log < 0) throw std::runtime_error("cannot open log file '" + log_path + "': " + std::strerror(errno));
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int status = 0;
  {
    SignalForwarding forwarding;
    received = 0;
    const pid_t pid = fork();
    if (pid < 0) {
      close(log);
      throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
    }
    if (pid == 0) {
      signal(SIGINT, SIG_DFL);
      signal(SIGTERM, SIG_DFL);
      dup2(log, STDOUT_FILENO);
      dup2(log, STDERR_FILENO);
      for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
      execvp(args[0], args.data());
      const std::string msg = std::string("cannot run ") + args[0] + ": " + std::strerror(errno) + "\n";
      (void)!write(STDERR_FILENO, msg.data(), msg.size());
      _exit(127);
    }
    child_pid = pid;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    child_pid = 0;
  }
  close(log);
  if (received) throw Interrupted("interrupted by signal " + std::to_string(int(received)));
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

std::string last_lines(const std::string& path, int lines) {
  std::ifstream in(path);
  std::deque<std::string> tail;
  std::string line;
  while (std::getline(in, line)) {
    tail.push_back(line);
    if (int(tail.size()) > lines) tail.pop_front();
  }
  std::string s;
  for (const auto& l : tail) s += "  | " + l + "\n";
  return s;
}

}  // namespace granular::study
