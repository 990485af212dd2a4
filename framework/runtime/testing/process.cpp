#include "framework/runtime/testing/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::testing {

namespace {
int Decode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}
}  // namespace

Process::Process(std::string name, std::vector<std::string> argv,
                 const std::map<std::string, std::string>& env, std::string log_file)
    : name_(std::move(name)), log_file_(std::move(log_file)) {
  if (argv.empty()) throw Error(fmt::format("process '{}': empty command", name_));
  // Everything the child needs is prepared before fork (no allocation after it).
  std::vector<char*> args;
  for (auto& a : argv)
    args.push_back(a.data());
  args.push_back(nullptr);
  std::vector<std::pair<std::string, std::string>> vars(env.begin(), env.end());
  const int log_fd = ::open(log_file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    throw Error(fmt::format("process '{}': cannot open log '{}': {}", name_, log_file_,
                            std::strerror(errno)));
  }
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    ::close(log_fd);
    throw Error(fmt::format("process '{}': fork failed: {}", name_, std::strerror(errno)));
  }
  if (pid_ == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    ::setpgid(0, 0);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    for (const auto& [k, v] : vars)
      ::setenv(k.c_str(), v.c_str(), 1);
    ::execvp(args[0], args.data());
    const char* msg = "exec failed: ";
    (void)!::write(STDERR_FILENO, msg, std::strlen(msg));
    (void)!::write(STDERR_FILENO, std::strerror(errno), std::strlen(std::strerror(errno)));
    ::_exit(127);
  }
  ::close(log_fd);
}

Process::~Process() {
  if (!exit_code_) Terminate();
}

bool Process::Running() {
  if (exit_code_) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    exit_code_ = Decode(status);
    return false;
  }
  return true;
}

std::optional<int> Process::Wait(std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (Running()) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return exit_code_;
}

void Process::Signal(int signal) {
  if (Running()) ::kill(pid_, signal);
}

int Process::Terminate(std::chrono::nanoseconds grace) {
  Signal(SIGTERM);
  if (auto code = Wait(grace)) return *code;
  ::kill(-pid_, SIGKILL);  // the whole process group: also children a launcher left behind
  int status = 0;
  if (::waitpid(pid_, &status, 0) == pid_) exit_code_ = Decode(status);
  return exit_code_.value_or(-1);
}

std::string Process::Output() const {
  std::ifstream in(log_file_);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<pid_t> Process::ChildrenMatching(const std::string& needle) const {
  std::vector<pid_t> out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string pid_text = entry.path().filename().string();
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(line.substr(close + 2));
    char state;
    pid_t ppid = 0;
    fields >> state >> ppid;
    if (ppid != pid_) continue;
    std::ifstream cmdline_file(entry.path() / "cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(cmdline_file)), {});
    for (char& c : cmdline)
      if (c == '\0') c = ' ';
    if (cmdline.find(needle) != std::string::npos) out.push_back(std::stoi(pid_text));
  }
  return out;
}

}  // namespace ambidex::testing
