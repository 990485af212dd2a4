#pragma once
/// @file
/// The two XML documents of DDS Security's access control (OMG DDS Security 1.1, section 9.4),
/// before they are signed. The governance document says what a domain protects: here every
/// topic, with authentication required, read and write access control, and encrypted data,
/// metadata, discovery and liveliness. The permissions document holds one grant per identity:
/// the topics it may publish and subscribe to, everything else denied.
#include <set>
#include <string>
#include <vector>

namespace ambidex::security {

/// What one identity may do.
struct Grant {
  std::string name;                 ///< the identity (a graph process, or the whole graph)
  std::string subject;              ///< its certificate's subject, e.g. "CN=planning,O=Ambidex"
  std::set<std::string> publish;    ///< topics it may write
  std::set<std::string> subscribe;  ///< topics it may read
};

/// A governance document for domains [first_domain, last_domain] that protects every topic.
std::string GovernanceXml(unsigned first_domain, unsigned last_domain);

/// A permissions document with `grants`, each valid for domains [first_domain, last_domain]
/// from `not_before` to `not_after` (UTC, "YYYY-MM-DDTHH:MM:SS"). Topic names are written as
/// they are: a name with a DDS wildcard (*?[]) or an XML special character is refused.
/// @throws InputError for such a topic name.
std::string PermissionsXml(const std::vector<Grant>& grants, unsigned first_domain,
                           unsigned last_domain, const std::string& not_before,
                           const std::string& not_after);

}  // namespace ambidex::security
