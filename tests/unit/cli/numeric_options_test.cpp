// Every numeric option of every `ambidex` command refuses what it cannot use, at parse time,
// with exit 2 and a message naming the option (tools/ambidex/number_option.hpp). The commands
// and their options are read from the help pages, so an option added later without its range
// fails here.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <chrono>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "framework/runtime/testing/system_test.hpp"
#include "tests/support/run_tool.hpp"

namespace ambidex::test {
namespace {

using namespace std::chrono_literals;
using test_support::RunAmbidex;
using test_support::Stderr;

const std::string kTool = AMBIDEX_BINARY_DIR "/bin/ambidex";
const std::string kExample = AMBIDEX_SOURCE_DIR "/scenes/example.yaml";
const std::string kKitchen = AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml";

// The lines of the section `title` ("Subcommands:", "Options:") of a help page.
std::vector<std::string> Section(const std::string& help, const std::string& title) {
  std::vector<std::string> lines;
  std::istringstream in(help);
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line == title) {
      inside = true;
    } else if (inside && line.empty()) {
      break;
    } else if (inside && line.rfind("  ", 0) == 0 && line[2] != ' ') {
      lines.push_back(line.substr(2));
    }
  }
  return lines;
}

// Every leaf command: "run", "bench plan", "topic pub", ...
std::vector<std::string> Commands(const std::string& path = "") {
  const std::string help = RunAmbidex(path + " --help").out;
  const std::vector<std::string> subcommands = Section(help, "Subcommands:");
  if (subcommands.empty()) return {path};
  std::vector<std::string> leaves;
  for (const std::string& line : subcommands) {
    const std::string name = line.substr(0, line.find(' '));
    for (const std::string& leaf : Commands(path.empty() ? name : path + " " + name))
      leaves.push_back(leaf);
  }
  return leaves;
}

struct NumericOption {
  std::string name;  // the long name, e.g. --duration
  std::string type;  // as the help shows it, e.g. FLOAT:(0, 1000000]
};

std::vector<NumericOption> NumericOptions(const std::string& command) {
  std::vector<NumericOption> options;
  for (const std::string& line : Section(RunAmbidex(command + " --help").out, "Options:")) {
    std::istringstream words(line);
    std::string names, type;
    words >> names >> type;
    if (type.rfind("FLOAT", 0) != 0 && type.rfind("INT", 0) != 0 && type.rfind("UINT", 0) != 0)
      continue;
    const std::string rest = line.substr(line.find(type));  // the range may hold a space
    options.push_back({names.substr(names.rfind(',') + 1), rest.substr(0, rest.find("]") + 1)});
  }
  return options;
}

TEST(NumericOptions, EveryNumericOptionOfEveryCommandHasARangeAndRefusesNonNumbers) {
  const std::vector<std::string> commands = Commands();
  ASSERT_GE(commands.size(), 15u);
  int checked = 0;
  for (const std::string& command : commands) {
    for (const NumericOption& o : NumericOptions(command)) {
      ++checked;
      EXPECT_NE(o.type.find(':'), std::string::npos)
          << command << " " << o.name << " " << o.type << ": declared without its range";
      for (const char* bad : {"nan", "-inf", "1e999", "-99999999999999999999", "4x"}) {
        const auto r = RunAmbidex(command + " " + o.name + "=" + bad, Stderr::kMerge);
        EXPECT_EQ(r.exit_code, 2) << command << " " << o.name << "=" << bad << "\n" << r.out;
        EXPECT_NE(r.out.find(o.name + ": "), std::string::npos)
            << command << " " << o.name << "=" << bad << "\n"
            << r.out;
      }
    }
  }
  EXPECT_GE(checked, 40);
}

TEST(NumericOptions, TheProbesFindingsAreRefusedNamingTheOption) {
  const struct {
    std::string args, message;
  } cases[] = {
      {"run " + kExample + " --duration inf", "--duration: 'inf' is not a finite number"},
      {"run " + kExample + " --duration 0", "--duration: 0 is outside (0, 1000000]"},
      {"run " + kExample + " --domain -1", "--domain: -1 is outside [0, 230]"},
      {"launch " + kExample + " --domain 231", "--domain: 231 is outside [0, 230]"},
      {"plan " + kKitchen + " --timeout-ms inf", "--timeout-ms: 'inf' is not a finite number"},
      {"demo --realtime-factor 0", "--realtime-factor: 0 is outside [0.001, 1000000]"},
      {"plan " + kKitchen + " --seed -1", "--seed: -1 is outside [0, 18446744073709551615]"},
      {"bench plan " + kKitchen + " --runs 0", "--runs: 0 is outside [1, 1000000]"},
      {"bench mbm p.json --limit -1", "--limit: -1 is outside [0, 18446744073709551615]"},
      {"scene generate -o x.yaml --seed 1.5", "--seed: '1.5' is not an integer"},
      {"topic pub counter '{}' --rate 0", "--rate: 0 is outside [1e-06, 1000000]"},
      {"topic echo counter --count 0", "--count: 0 is outside [1, 2147483647]"},
  };
  for (const auto& c : cases) {
    const auto r = RunAmbidex(c.args, Stderr::kMerge);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
  }
}

TEST(NumericOptions, RunWithDurationNanEndsAtOnceInsteadOfRunningForever) {
  testing::SystemTest st;
  testing::Process& run = st.Start("run", {kTool, "run", kExample, "--duration", "nan"});
  EXPECT_EQ(run.Wait(30s), std::optional<int>(2)) << run.Output();
  EXPECT_NE(run.Output().find("--duration: 'nan' is not a finite number"), std::string::npos)
      << run.Output();
}

TEST(NumericOptions, ABadDomainInTheEnvironmentIsBadInputNamingIt) {
  // This test's own environment, for the commands it runs (each test runs in its own process).
  ASSERT_EQ(::setenv("AMBIDEX_DOMAIN_ID", "-1", 1), 0);
  for (const std::string command : {"run", "launch"}) {
    const auto r = RunAmbidex(command + " " + kExample + (command == "run" ? " --duration 5" : ""),
                              Stderr::kMerge);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.out;
    EXPECT_NE(r.out.find("$AMBIDEX_DOMAIN_ID: -1 is outside [0, 230]"), std::string::npos)
        << command << "\n"
        << r.out;
  }
  ::unsetenv("AMBIDEX_DOMAIN_ID");
}

TEST(NumericOptions, NumbersInsideOptionValuesAreCheckedToo) {
  auto r =
      RunAmbidex("plan " + kKitchen + " --eef left --goal shoulder_1_left=nan", Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--goal 'shoulder_1_left=nan': 'nan' is not a finite number"),
            std::string::npos)
      << r.out;
  r = RunAmbidex("robot fk " AMBIDEX_SOURCE_DIR
                 "/robots/armar3/armar3.urdf --link tcp_right --joint elbow_right=1x",
                 Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--joint elbow_right: '1x' is not a number"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace ambidex::test
