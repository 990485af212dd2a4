/// `ambidex security init DIR --graph GRAPH [--arg NAME=VALUE]... [--days N]`: makes the DDS
/// Security files of a graph (framework/runtime/security/security_directory.hpp): a test CA, an
/// identity per graph process and one for the whole graph, and the signed governance and
/// permissions documents, each process granted exactly the topics its components read and write.
/// A graph runs secured when it names the directory (`security: DIR`). Running it again keeps
/// the CA and the identities and re-issues the documents for the graph as it is now. Exit 0, or
/// 2 for a graph that does not validate or a directory that cannot be written.
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "framework/runtime/security/security_directory.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/graph_loading.hpp"
#include "tools/ambidex/number_option.hpp"

namespace ambidex::tools {
namespace {

/// Certificate validity: a day to a century.
constexpr NumberRange<int> kDays = InRange(1, 36'500);

struct InitOptions {
  std::string directory;
  std::string graph;
  std::vector<std::string> args;
  int days = 365;
};

int Init(const InitOptions& o) {
  plugin::ComponentRegistry registry;
  const graph::CheckedGraph g = LoadValidGraph(o.graph, o.args, registry);
  const std::vector<security::Grant> grants = security::GraphGrants(g.model, registry);
  const security::SecurityInitReport report =
      security::InitSecurityDirectory(o.directory, grants, {.days = o.days});
  const auto names = [](const std::vector<std::string>& v) {
    return v.empty() ? std::string("none") : fmt::format("{}", fmt::join(v, ", "));
  };
  fmt::print("{}: {} CA; identities made: {}; kept: {}\n", o.directory,
             report.new_ca ? "new" : "kept the", names(report.new_identities),
             names(report.kept_identities));
  for (const security::Grant& grant : grants) {
    fmt::print("  {}: publishes {}; subscribes to {}\n", grant.name, fmt::join(grant.publish, ", "),
               fmt::join(grant.subscribe, ", "));
  }
  if (g.model.security.directory.empty()) {
    fmt::print("the graph has no 'security' yet: add `security: {}` to {}\n", o.directory, o.graph);
  }
  return kExitOk;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* security = root.add_subcommand("security", "DDS Security: init");
  security->require_subcommand(1);
  CLI::App* init = security->add_subcommand(
      "init",
      "Make a test CA, an identity per graph process and the signed governance and permissions "
      "documents (each process granted exactly its topics) in DIR");
  auto o = std::make_shared<InitOptions>();
  init->add_option("DIR", o->directory, "the directory to write (created when missing)")
      ->required();
  init->add_option("--graph", o->graph, "the graph whose processes get identities and grants")
      ->required();
  init->add_option("--arg", o->args, "NAME=VALUE: set a graph argument (repeatable)")
      ->allow_extra_args(false);
  AddNumber(*init, "--days", o->days,
            "validity of new certificates and of the grants (default 365)", kDays);
  init->callback([o, &exit_code] { exit_code = Init(*o); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(security, ambidex::tools::Setup);
