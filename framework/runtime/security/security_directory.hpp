#pragma once
/// @file
/// What `ambidex security init DIR --graph GRAPH` makes (docs/security.md): a test CA, an identity
/// per graph process plus one for the whole graph in one process, a governance document that
/// protects every topic, and a permissions document that grants each identity exactly the topics
/// its components read and write. The layout is transport::SecurityFilesIn's.
#include <string>
#include <vector>

#include "framework/runtime/graph/graph_model.hpp"
#include "framework/runtime/security/access_documents.hpp"

namespace ambidex::plugin {
class ComponentRegistry;
}

namespace ambidex::security {

/// One grant per process of a validated graph, in graph order, and last the whole graph's
/// (transport::kWholeGraphIdentity). A process publishes the topics of its components' output
/// ports and subscribes to those of their input ports, after remapping; every process also
/// publishes the runtime's component status topic and reads its clock topic
/// (component::RuntimeOptions' defaults). The whole graph's identity publishes what any process
/// publishes and subscribes to every topic of the graph, so that a test or tool that watches the
/// graph can use it.
/// @throws InputError (at the process) for a process name that cannot be a certificate subject
/// (only letters, digits, '_', '-' and '.'), or one named like the whole-graph identity in a graph
/// of several processes.
std::vector<Grant> GraphGrants(const graph::GraphModel& graph,
                               const plugin::ComponentRegistry& registry);

struct SecurityInitOptions {
  int days = 365;  ///< validity of new certificates and of the permissions
  unsigned first_domain = 0;
  unsigned last_domain = 230;  ///< transport::kMaxDomainId
};

/// What InitSecurityDirectory did.
struct SecurityInitReport {
  bool new_ca = false;                       ///< false: the directory's CA was kept
  std::vector<std::string> new_identities;   ///< identities made now
  std::vector<std::string> kept_identities;  ///< identities kept (signed by the CA, valid)
};

/// Writes `directory` for `grants`. An existing CA (ca.cert.pem and ca.key.pem) and the
/// identities it signed that are still valid are kept, so that re-running after a graph change
/// only re-issues the documents; the governance and permissions documents are always rewritten
/// and signed again. Private keys are written with mode 0600.
/// @throws InputError when the directory has a CA certificate without its key (or the other way
/// round), or cannot be written; Error when OpenSSL fails.
SecurityInitReport InitSecurityDirectory(const std::string& directory,
                                         const std::vector<Grant>& grants,
                                         const SecurityInitOptions& options = {});

}  // namespace ambidex::security
