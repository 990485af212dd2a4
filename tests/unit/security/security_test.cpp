// DDS Security's files: the test CA, the signed documents, the grants a graph needs, the
// directory `ambidex security init` writes, the graph's `security` setting, and what Cyclone's
// plugins then enforce on a participant of this process.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/common/error.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/graph/graph_loader.hpp"
#include "framework/runtime/security/security_directory.hpp"
#include "framework/runtime/security/test_pki.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/unit/graph/graph_test_util.hpp"

namespace ambidex::security {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  return test_support::ReadFile(p.string());
}

// A fresh folder per call, under this test process's scratch folder.
fs::path FreshDir() {
  static int n = 0;
  const fs::path dir = test_support::TestTempDir() / ("security-" + std::to_string(++n));
  fs::remove_all(dir);
  return dir;
}

// Two processes: a talker on "chatter" remapped to "news", a listener that reads it.
constexpr const char* kGraph = R"(processes:
  - name: speaker
    components:
      - {type: test::Talker, name: talker, remaps: {out: news}}
  - name: ear
    components:
      - {type: test::Listener, name: listener, remaps: {in: news}}
)";

graph::GraphModel LoadText(const std::string& text, const std::string& file = "/g/graph.yaml") {
  std::vector<graph::Diagnostic> errors;
  graph::GraphModel g = graph::LoadYamlGraph(text, file, {}, errors);
  for (const auto& e : errors)
    ADD_FAILURE() << e.ToString();
  return g;
}

std::vector<Grant> Grants(const std::string& text) {
  plugin::ComponentRegistry registry;
  graph::testing::FillRegistry(registry);
  return GraphGrants(LoadText(text), registry);
}

TEST(TestPki, AnIdentityVerifiesAgainstItsCaOnly) {
  const KeyAndCertificate ca = MakeCertificateAuthority("ca", 2);
  const KeyAndCertificate other = MakeCertificateAuthority("ca", 2);
  const KeyAndCertificate id = MakeIdentity(ca, "planning", 2);
  EXPECT_TRUE(CertificateVerifies(id.certificate_pem, ca.certificate_pem));
  EXPECT_FALSE(CertificateVerifies(id.certificate_pem, other.certificate_pem));
  EXPECT_TRUE(CertificateVerifies(ca.certificate_pem, ca.certificate_pem));
  EXPECT_NE(id.key_pem, ca.key_pem);
}

TEST(TestPki, ASignedDocumentVerifiesAndATamperedOneDoesNot) {
  const KeyAndCertificate ca = MakeCertificateAuthority("ca", 2);
  const std::string doc = "<dds>\n  <permissions/>\n</dds>\n";
  const std::string signed_doc = SignSmime(ca, doc);
  EXPECT_EQ(VerifySmime(signed_doc, ca.certificate_pem), doc);
  std::string tampered = signed_doc;
  tampered.replace(tampered.find("permissions"), 11, "PERMISSIONS");
  EXPECT_THROW(VerifySmime(tampered, ca.certificate_pem), Error);
  EXPECT_THROW(VerifySmime(signed_doc, MakeCertificateAuthority("ca", 2).certificate_pem), Error);
  // An identity (CA:FALSE, no S/MIME purpose) is not a signer of documents.
  const KeyAndCertificate id = MakeIdentity(ca, "x", 2);
  EXPECT_THROW(VerifySmime(SignSmime(id, doc), ca.certificate_pem), Error);
}

TEST(AccessDocuments, PermissionsRefuseWildcardTopicsAndListEachRule) {
  Grant g{.name = "a", .subject = SubjectName("a"), .publish = {"x/y"}, .subscribe = {}};
  const std::string xml = PermissionsXml({g}, 3, 7, "2026-01-01T00:00:00", "2027-01-01T00:00:00");
  EXPECT_NE(xml.find("<subject_name>CN=a,O=Ambidex</subject_name>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<topic>x/y</topic>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<min>3</min><max>7</max>"), std::string::npos) << xml;
  EXPECT_EQ(xml.find("<subscribe>"), std::string::npos) << "an empty rule is left out\n" << xml;
  for (const char* bad : {"x*", "a?b", "[ab]", "a<b", ""}) {
    g.publish = {bad};
    EXPECT_THROW(PermissionsXml({g}, 0, 1, "a", "b"), InputError) << bad;
  }
  EXPECT_NE(GovernanceXml(0, 230).find("<data_protection_kind>ENCRYPT"), std::string::npos);
}

TEST(GraphGrants, EachProcessGetsTheTopicsOfItsPortsAfterRemapping) {
  const std::vector<Grant> grants = Grants(kGraph);
  ASSERT_EQ(grants.size(), 3u);
  EXPECT_EQ(grants[0].name, "speaker");
  EXPECT_EQ(grants[0].subject, "CN=speaker,O=Ambidex");
  const std::set<std::string> status = {"ambidex/component_status"};
  EXPECT_EQ(grants[0].publish, (std::set<std::string>{"ambidex/component_status", "news"}));
  EXPECT_EQ(grants[0].subscribe, (std::set<std::string>{"clock"}));
  EXPECT_EQ(grants[1].name, "ear");
  EXPECT_EQ(grants[1].publish, status);
  EXPECT_EQ(grants[1].subscribe, (std::set<std::string>{"clock", "news"}));
  EXPECT_EQ(grants[2].name, transport::kWholeGraphIdentity);
  EXPECT_EQ(grants[2].publish, (std::set<std::string>{"ambidex/component_status", "news"}));
  EXPECT_EQ(grants[2].subscribe,
            (std::set<std::string>{"ambidex/component_status", "clock", "news"}));
}

TEST(GraphGrants, NamesThatCannotBeSubjectsAreRefusedAtTheProcess) {
  for (const char* name : {"a,b", "a/b", "CN=x", "ambidex"}) {
    const std::string text = fmt::format(
        "processes:\n  - name: \"{}\"\n    components: [{{type: test::Listener, name: l}}]\n"
        "  - name: other\n    components: [{{type: test::Talker, name: t}}]\n",
        name);
    try {
      Grants(text);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("/g/graph.yaml:2:"), std::string::npos) << e.what();
    }
  }
}

TEST(SecurityDirectory, ReRunKeepsTheCaAndIdentitiesAndReissuesTheDocuments) {
  const fs::path dir = FreshDir();
  const std::vector<Grant> grants = Grants(kGraph);
  const SecurityInitReport first = InitSecurityDirectory(dir, grants, {.days = 3});
  EXPECT_TRUE(first.new_ca);
  EXPECT_EQ(first.new_identities, (std::vector<std::string>{"speaker", "ear", "ambidex"}));
  const transport::SecurityFiles ear = transport::SecurityFilesIn(dir, "ear");
  EXPECT_EQ(transport::FirstMissingFile(ear), "");
  struct stat st {};
  ASSERT_EQ(::stat(ear.private_key.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const std::string ca = Read(ear.identity_ca);
  EXPECT_TRUE(CertificateVerifies(Read(ear.identity_certificate), ca));
  EXPECT_NE(VerifySmime(Read(ear.permissions), ca).find("<grant name=\"ear\">"), std::string::npos);
  EXPECT_NE(VerifySmime(Read(ear.governance), ca).find("domain_rule"), std::string::npos);

  const std::string ear_cert = Read(ear.identity_certificate);
  const SecurityInitReport second = InitSecurityDirectory(dir, grants, {.days = 3});
  EXPECT_FALSE(second.new_ca);
  EXPECT_TRUE(second.new_identities.empty());
  EXPECT_EQ(second.kept_identities.size(), 3u);
  EXPECT_EQ(Read(ear.identity_certificate), ear_cert);
  EXPECT_EQ(Read(ear.identity_ca), ca);

  fs::remove(dir / "ca.key.pem");
  EXPECT_THROW(InitSecurityDirectory(dir, grants), InputError);
}

TEST(GraphSecurity, TheDirectoryIsTakenFromTheGraphFolderAndOnlyFromTheTopLevel) {
  const graph::GraphModel g = LoadText(std::string("security: certs\n") + kGraph);
  EXPECT_EQ(g.security.directory, "/g/certs");
  EXPECT_EQ(g.security.location.ToString(), "/g/graph.yaml:1:11");
  EXPECT_NE(graph::Describe(g).find("security /g/certs"), std::string::npos);
  EXPECT_TRUE(LoadText(kGraph).security.directory.empty());
  std::vector<graph::Diagnostic> errors;
  const graph::GraphModel xml = graph::LoadXmlGraph(
      "<graph security=\"/abs/dir\">\n  <process name=\"p\">\n"
      "    <component type=\"test::Talker\" name=\"t\"/>\n  </process>\n</graph>\n",
      "/g/graph.xml", {}, errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(xml.security.directory, "/abs/dir");

  const fs::path dir = FreshDir();
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "inner.yaml") << "security: x\n" << kGraph;
  std::ofstream(dir / "top.yaml") << "include: [{file: sub/inner.yaml}]\n";
  graph::LoadGraph(dir / "top.yaml", {}, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].ToString().find("inner.yaml:1:11: error: 'security' is set by the top-level"),
            std::string::npos)
      << errors[0].ToString();
  // An included graph whose setting is empty (its argument left at "") is fine, and the top
  // level's own setting holds.
  errors.clear();
  std::ofstream(dir / "sub" / "empty.yaml") << "security: \"\"\n" << kGraph;
  std::ofstream(dir / "top2.yaml") << "security: certs\ninclude: [{file: sub/empty.yaml}]\n";
  const graph::GraphModel top = graph::LoadGraph(dir / "top2.yaml", {}, errors);
  EXPECT_TRUE(errors.empty()) << errors[0].ToString();
  EXPECT_EQ(top.security.directory, (dir / "certs").string());
}

TEST(GraphSecurity, AMissingFileNamesTheSettingAndTheCommandThatMakesIt) {
  EXPECT_FALSE(graph::SecurityFilesOf(LoadText(kGraph), "ear").has_value());
  const graph::GraphModel g = LoadText(std::string("security: certs\n") + kGraph);
  try {
    graph::SecurityFilesOf(g, "ear");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/g/graph.yaml:1:11: DDS Security: /g/certs/"), std::string::npos) << what;
    EXPECT_NE(what.find("ambidex security init /g/certs --graph /g/graph.yaml"), std::string::npos)
        << what;
  }
}

// What Cyclone's plugins enforce on a participant made with the files: a process writes and reads
// only the topics its grant names.
TEST(SecuredParticipant, CreatesOnlyTheReadersAndWritersItsGrantNames) {
  const fs::path dir = FreshDir();
  InitSecurityDirectory(dir, Grants(kGraph));
  const transport::DomainLease lease = transport::DomainLease::Acquire();
  transport::Participant ear(lease.id(), transport::SecurityFilesIn(dir, "ear"));
  EXPECT_TRUE(ear.secured());
  const component::Qos qos = component::Qos::Reliable(10);
  EXPECT_NO_THROW(transport::Subscriber<ambidex_msgs_Counter>(ear, "news", qos));
  EXPECT_NO_THROW(
      transport::Publisher<ambidex_msgs_ComponentStatus>(ear, "ambidex/component_status", qos));
  EXPECT_THROW(transport::Publisher<ambidex_msgs_Counter>(ear, "news", qos), TransportError);
  EXPECT_THROW(transport::Subscriber<ambidex_msgs_Counter>(ear, "chatter", qos), TransportError);
  EXPECT_THROW(transport::Publisher<ambidex_msgs_Counter>(ear, "chatter", qos), TransportError);
}

TEST(SecuredParticipant, AnIdentityOfAnotherCaOrWithoutAGrantIsRefused) {
  const fs::path dir = FreshDir(), other = FreshDir();
  InitSecurityDirectory(dir, Grants(kGraph));
  InitSecurityDirectory(other, Grants(kGraph));
  const transport::DomainLease lease = transport::DomainLease::Acquire();
  // Its own certificate with the other directory's CA and documents.
  transport::SecurityFiles mixed = transport::SecurityFilesIn(dir, "ear");
  mixed.identity_certificate = transport::SecurityFilesIn(other, "ear").identity_certificate;
  mixed.private_key = transport::SecurityFilesIn(other, "ear").private_key;
  EXPECT_THROW(transport::Participant(lease.id(), mixed), TransportError);
  // A certificate of the right CA for an identity the permissions do not name.
  const KeyAndCertificate ca{Read(dir / "ca.key.pem"), Read(dir / "ca.cert.pem")};
  const KeyAndCertificate stranger = MakeIdentity(ca, "stranger", 2);
  std::ofstream(dir / "identities" / "stranger.cert.pem") << stranger.certificate_pem;
  std::ofstream(dir / "identities" / "stranger.key.pem") << stranger.key_pem;
  EXPECT_THROW(transport::Participant(lease.id(), transport::SecurityFilesIn(dir, "stranger")),
               TransportError);
  transport::SecurityFiles missing = transport::SecurityFilesIn(dir, "nobody");
  EXPECT_THROW(transport::Participant(lease.id(), missing), InputError);
}

}  // namespace
}  // namespace ambidex::security
