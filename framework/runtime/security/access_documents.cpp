#include "framework/runtime/security/access_documents.hpp"

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::security {
namespace {

constexpr const char* kSchemaAttributes =
    R"(xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" )"
    R"(xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/)";

std::string Domains(unsigned first, unsigned last, const char* indent) {
  return fmt::format(
      "{0}<domains>\n{0}  <id_range><min>{1}</min><max>{2}</max></id_range>\n"
      "{0}</domains>\n",
      indent, first, last);
}

// A name as Cyclone's permissions matcher reads it: no wildcard (a topic name is matched as a
// pattern) and nothing XML would need escaped.
void CheckLiteral(const std::string& what, const std::string& text) {
  if (text.find_first_of("*?[]<>&\"'") != std::string::npos || text.empty()) {
    throw InputError(fmt::format(
        "{} '{}' cannot be granted: it is empty or has one of * ? [ ] < > & \" '", what, text));
  }
}

std::string Topics(const char* rule, const std::set<std::string>& topics) {
  if (topics.empty()) return "";
  std::string out = fmt::format("        <{}>\n          <topics>\n", rule);
  for (const std::string& t : topics) {
    CheckLiteral("topic", t);
    out += fmt::format("            <topic>{}</topic>\n", t);
  }
  return out + fmt::format("          </topics>\n        </{}>\n", rule);
}

}  // namespace

std::string GovernanceXml(unsigned first_domain, unsigned last_domain) {
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds {}omg_shared_ca_governance.xsd\">\n"
      "  <domain_access_rules>\n"
      "    <domain_rule>\n"
      "{}"
      "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      "      <enable_join_access_control>true</enable_join_access_control>\n"
      "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
      "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
      "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
      "      <topic_access_rules>\n"
      "        <topic_rule>\n"
      "          <topic_expression>*</topic_expression>\n"
      "          <enable_discovery_protection>true</enable_discovery_protection>\n"
      "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
      "          <enable_read_access_control>true</enable_read_access_control>\n"
      "          <enable_write_access_control>true</enable_write_access_control>\n"
      "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
      "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
      "        </topic_rule>\n"
      "      </topic_access_rules>\n"
      "    </domain_rule>\n"
      "  </domain_access_rules>\n"
      "</dds>\n",
      kSchemaAttributes, Domains(first_domain, last_domain, "      "));
}

std::string PermissionsXml(const std::vector<Grant>& grants, unsigned first_domain,
                           unsigned last_domain, const std::string& not_before,
                           const std::string& not_after) {
  std::string out = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds {}omg_shared_ca_permissions.xsd\">\n"
      "  <permissions>\n",
      kSchemaAttributes);
  for (const Grant& g : grants) {
    CheckLiteral("identity", g.name);
    CheckLiteral("subject", g.subject);
    out += fmt::format(
        "    <grant name=\"{}\">\n"
        "      <subject_name>{}</subject_name>\n"
        "      <validity><not_before>{}</not_before><not_after>{}</not_after></validity>\n"
        "      <allow_rule>\n{}{}{}      </allow_rule>\n"
        "      <default>DENY</default>\n"
        "    </grant>\n",
        g.name, g.subject, not_before, not_after, Domains(first_domain, last_domain, "        "),
        Topics("publish", g.publish), Topics("subscribe", g.subscribe));
  }
  return out + "  </permissions>\n</dds>\n";
}

}  // namespace ambidex::security
