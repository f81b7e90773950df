// `porodem serve` as a child process for the end-to-end tests: started on a free port
// (--port 0, read back from its first line), stopped with SIGTERM or SIGKILL.
#pragma once

#include <chrono>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace porodem::testing {

class ServeProcess {
 public:
  ServeProcess(const std::string& data_dir, int workers, std::vector<std::string> extra = {}) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe");
    std::vector<std::string> args = {PORODEM_BINARY, "serve", "--port", "0", "--data", data_dir,
                                     "--workers", std::to_string(workers)};
    args.insert(args.end(), extra.begin(), extra.end());
    const std::string log = data_dir + "/serve.log";
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], 1);
      const int err = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (err >= 0) dup2(err, 2);
      close(out[0]);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(PORODEM_BINARY, argv.data());
      _exit(127);
    }
    close(out[1]);
    out_ = out[0];
    // "porodem <version>: listening on http://127.0.0.1:<port>/ (...)"
    std::string line;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (line.find('\n') == std::string::npos && std::chrono::steady_clock::now() < end) {
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, 200) <= 0) continue;
      char buf[512];
      const auto n = read(out_, buf, sizeof buf);
      if (n <= 0) break;
      line.append(buf, static_cast<std::size_t>(n));
    }
    const auto at = line.find("http://127.0.0.1:");
    if (at == std::string::npos) {
      kill9();
      throw std::runtime_error("porodem serve did not start: \"" + line + "\" (see " + log + ")");
    }
    port_ = std::stoi(line.substr(at + 17));
  }
  ~ServeProcess() {
    if (pid_ > 0) kill9();
    if (out_ >= 0) close(out_);
  }
  ServeProcess(const ServeProcess&) = delete;
  ServeProcess& operator=(const ServeProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }

  void kill9() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  // SIGTERM; returns the exit status, or -1 when it had not exited after `timeout_s`.
  int terminate(double timeout_s = 10) {
    ::kill(pid_, SIGTERM);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      usleep(20000);
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  int port_ = 0;
};

// Runs the porodem binary with arguments; returns the exit status, fills `output`
// (stdout and stderr together).
inline int run_porodem(const std::vector<std::string>& args, std::string& output) {
  std::string cmd = std::string(PORODEM_BINARY);
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  output.clear();
  while (const auto n = fread(buf, 1, sizeof buf, p)) output.append(buf, n);
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace porodem::testing
