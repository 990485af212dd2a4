// Fuzz target: the graph loaders (graph::LoadYamlGraph, graph::LoadXmlGraph) with includes and
// arguments, behind `ambidex graph validate|run|launch`. The first byte chooses the syntax; the
// rest is `--arg` assignments, one per line, then a NUL byte and the graph text (without a NUL,
// all of it is the graph). The text is loaded as if it were tests/fuzz/graph_includes/
// fuzz_input.*, so it can include the small graphs there. Contract: every problem is a
// diagnostic that names a file and a line (or, for a `--arg` of the command line, no file), and a
// bad `--arg` is an InputError.
#include <string>
#include <vector>

#include "framework/runtime/graph/graph_loader.hpp"
#include "tests/fuzz/fuzz_contract.hpp"

namespace {

using ambidex::graph::Diagnostic;

constexpr std::string_view kFolder = AMBIDEX_SOURCE_DIR "/tests/fuzz/graph_includes/";

void CheckDiagnostics(const std::vector<Diagnostic>& errors) {
  for (const Diagnostic& d : errors) {
    ambidex::fuzz::Require(!d.message.empty(), "an empty diagnostic");
    ambidex::fuzz::Require(d.location.file.empty() || d.location.line >= 1,
                           "a diagnostic that names a file but no line", d.ToString());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ambidex;
  if (size == 0) return 0;
  const bool xml = data[0] % 2 == 1;
  const std::string_view rest = fuzz::AsText(data + 1, size - 1);
  const std::size_t nul = rest.find('\0');
  graph::ArgumentValues args;
  std::string_view text = rest;
  if (nul != std::string_view::npos) {
    text = rest.substr(nul + 1);
    std::string_view lines = rest.substr(0, nul);
    while (!lines.empty()) {
      const std::size_t end = std::min(lines.find('\n'), lines.size());
      const std::string_view line = lines.substr(0, end);
      lines.remove_prefix(std::min(end + 1, lines.size()));
      fuzz::Expect([&] { graph::ParseArgumentAssignment(line, args); },
                   [](std::string_view message) {
                     fuzz::Require(!message.empty(), "an empty --arg error");
                   });
    }
  }
  std::vector<Diagnostic> errors;
  const std::string file = std::string(kFolder) + (xml ? "fuzz_input.xml" : "fuzz_input.yaml");
  fuzz::Expect(
      [&] {
        if (xml)
          graph::LoadXmlGraph(text, file, args, errors);
        else
          graph::LoadYamlGraph(text, file, args, errors);
      },
      [](std::string_view message) {
        fuzz::Violation("the loader threw instead of reporting a diagnostic", message);
      });
  CheckDiagnostics(errors);
  return 0;
}
