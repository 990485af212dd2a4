#include "framework/runtime/testing/system_test.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

namespace ambidex::testing {

namespace fs = std::filesystem;

namespace {
/// `../bin/ambidex` beside the shared library this function is in, or "" when there is none.
std::string AmbidexBesideThisLibrary() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&AmbidexBesideThisLibrary), &info) == 0 ||
      info.dli_fname == nullptr) {
    return {};
  }
  std::error_code ec;
  const fs::path library = fs::canonical(info.dli_fname, ec);
  if (ec) return {};
  const fs::path exe = library.parent_path().parent_path() / "bin" / "ambidex";
  return fs::exists(exe, ec) ? exe.string() : std::string();
}
}  // namespace

SystemTest::SystemTest(SystemTestOptions options)
    : options_(std::move(options)), lease_(transport::DomainLease::Acquire()) {
  if (options_.ambidex_exe.empty()) {
    const char* env = std::getenv("AMBIDEX_EXE");
    options_.ambidex_exe = env != nullptr && *env != '\0' ? env : AmbidexBesideThisLibrary();
    if (options_.ambidex_exe.empty()) options_.ambidex_exe = "ambidex";
  }
  if (options_.graph_dir.empty()) {
    const char* env = std::getenv("AMBIDEX_TEST_GRAPH_DIR");
    if (env != nullptr) options_.graph_dir = env;
  }
  log_dir_ = options_.log_dir;
  if (log_dir_.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    log_dir_ =
        fmt::format("{}/ambidex-systest-{}-d{}", tmp ? tmp : "/tmp", ::getpid(), lease_.id());
  }
  fs::create_directories(log_dir_);
  participant_ = std::make_unique<transport::Participant>(lease_.id(), options_.security);
  discovery_ = std::make_unique<transport::Discovery>(*participant_);
}

SystemTest::~SystemTest() {
  StopAll();
}

Process& SystemTest::Start(const std::string& name, std::vector<std::string> argv,
                           std::map<std::string, std::string> env) {
  env["AMBIDEX_DOMAIN_ID"] = std::to_string(lease_.id());
  const std::string log = fmt::format("{}/{}-{}.log", log_dir_, processes_.size(), name);
  processes_.push_back(std::make_unique<Process>(name, std::move(argv), env, log));
  return *processes_.back();
}

std::string SystemTest::ResolveGraph(const std::string& graph) const {
  if (fs::path(graph).is_absolute() || options_.graph_dir.empty()) return graph;
  return (fs::path(options_.graph_dir) / graph).string();
}

Process& SystemTest::Run(const std::string& graph, const std::string& process,
                         std::vector<std::string> extra) {
  std::vector<std::string> argv{options_.ambidex_exe, "run", ResolveGraph(graph)};
  if (!process.empty()) {
    argv.push_back("--process");
    argv.push_back(process);
  }
  argv.push_back("--domain");
  argv.push_back(std::to_string(lease_.id()));
  argv.insert(argv.end(), extra.begin(), extra.end());
  return Start(process.empty() ? "run" : process, std::move(argv));
}

Process& SystemTest::Launch(const std::string& graph, std::vector<std::string> extra) {
  std::vector<std::string> argv{options_.ambidex_exe, "launch", ResolveGraph(graph), "--domain",
                                std::to_string(lease_.id())};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return Start("launch", std::move(argv));
}

Process& SystemTest::Ambidex(const std::string& name, std::vector<std::string> args) {
  args.insert(args.begin(), options_.ambidex_exe);
  return Start(name, std::move(args));
}

bool SystemTest::WaitForEndpoints(const std::string& topic, std::size_t writers,
                                  std::size_t readers, std::chrono::nanoseconds timeout) {
  return discovery_->WaitForEndpoints(topic, writers, readers, timeout);
}

bool SystemTest::StopAll(std::chrono::nanoseconds grace) {
  bool ok = true;
  for (auto it = processes_.rbegin(); it != processes_.rend(); ++it) {
    const int code = (*it)->exit_code() ? *(*it)->exit_code() : (*it)->Terminate(grace);
    ok = ok && code == 0;
  }
  return ok;
}

}  // namespace ambidex::testing
