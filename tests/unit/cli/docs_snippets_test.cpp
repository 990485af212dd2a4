// Every code block of docs/system-tests.md, and the component of docs/graphs.md, shows code that is
// built and run: its lines appear, in order, in one of the files they are taken from (the guide's
// graph, test and CMakeLists, built and run as guide_system_test; or the project `ambidex plugin
// new gain` writes, which the install test builds and tests against an installed prefix). A block
// edited away from its source, or a source changed under its block, fails here, so the guides
// cannot rot.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::test {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

struct Block {
  int line = 0;  ///< of the opening fence in the document
  std::vector<std::string> lines;
};

std::vector<Block> FencedBlocks(const std::string& markdown) {
  std::vector<Block> blocks;
  const std::vector<std::string> lines = Lines(markdown);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("```", 0) != 0 || lines[i].size() == 3) continue;
    Block b;
    b.line = static_cast<int>(i) + 1;
    for (++i; i < lines.size() && lines[i] != "```"; ++i)
      b.lines.push_back(lines[i]);
    blocks.push_back(b);
  }
  return blocks;
}

/// True when every line of `block` (blank ones aside) occurs in `source` in the same order.
bool InOrder(const std::vector<std::string>& block, const std::vector<std::string>& source) {
  std::size_t at = 0;
  for (const std::string& line : block) {
    if (line.empty()) continue;
    while (at < source.size() && source[at] != line)
      ++at;
    if (at == source.size()) return false;
    ++at;
  }
  return true;
}

TEST(DocsSnippets, EveryBlockOfTheSystemTestGuideIsInAFileThatIsBuilt) {
  const fs::path root = AMBIDEX_SOURCE_DIR;
  const fs::path scaffold = test_support::TestTempDir() / "docs_snippets" / "gain";
  fs::remove_all(scaffold);
  const auto r = test_support::RunAmbidex("plugin new gain --dir " + scaffold.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::vector<fs::path> sources = {root / "tests/system/guide/guide.yaml",
                                   root / "tests/system/guide/guide_test.cpp",
                                   root / "tests/system/guide/CMakeLists.txt"};
  for (const auto& entry : fs::directory_iterator(scaffold))
    sources.push_back(entry.path());
  std::vector<std::vector<std::string>> texts;
  for (const fs::path& s : sources)
    texts.push_back(Lines(test_support::ReadFile(s.string())));

  std::vector<std::pair<std::string, Block>> blocks;
  for (const Block& b :
       FencedBlocks(test_support::ReadFile((root / "docs/system-tests.md").string())))
    blocks.emplace_back("docs/system-tests.md", b);
  ASSERT_GE(blocks.size(), 4u);
  // graphs.md: the component written from scratch (its first line names the class).
  for (const Block& b : FencedBlocks(test_support::ReadFile((root / "docs/graphs.md").string())))
    if (!b.lines.empty() && b.lines[0].rfind("class Gain final", 0) == 0)
      blocks.emplace_back("docs/graphs.md", b);
  ASSERT_EQ(blocks.back().first, "docs/graphs.md") << "docs/graphs.md shows no component";
  for (const auto& [doc, b] : blocks) {
    bool found = false;
    for (const auto& text : texts)
      found = found || InOrder(b.lines, text);
    EXPECT_TRUE(found) << doc << ":" << b.line
                       << ": this block is in none of the files it is taken from";
  }
}

}  // namespace
}  // namespace ambidex::test
