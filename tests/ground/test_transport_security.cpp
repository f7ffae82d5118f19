// The start-up check of the ground link's DDS Security configuration (fail closed): what it
// accepts and what it refuses, on configurations written here (no DDS entity is created; the
// plugins are loaded with Cyclone's own loader, as the participant would). The end-to-end
// refusals of fsw and console are ground.security_fail_closed.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "io/dds/link_security.hpp"
#include "io/dds/transport_security.hpp"

namespace fd = fsw::io::dds;

namespace {

constexpr const char* kPlaceholder = "placeholder, not a credential\n";

std::string sh(const std::string& cmd) {  // runs cmd; its status
  return std::to_string(std::system(cmd.c_str()));
}

class transport_security_config : public ::testing::Test {
 protected:
  // One credential set for the suite (make-credentials, outside the repository), and the
  // material of the identity cases made from it with openssl.
  static void SetUpTestSuite() {
    char tmpl[] = "/tmp/fsw-transport-security-set-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    set_ = tmpl;
    const std::string s = set_ + "/set";
    const std::string mc = MAKE_CREDENTIALS;
    ASSERT_EQ(sh(mc + " " + s + " >/dev/null"), "0");
    ASSERT_EQ(sh(mc + " " + s + " --add expired --role operator --expired >/dev/null"), "0");
    ASSERT_EQ(sh(mc + " " + s + " --add revoked --role operator >/dev/null && " + mc + " " + s + " --revoke revoked >/dev/null"), "0");
    ASSERT_EQ(sh(mc + " " + set_ + "/other >/dev/null"), "0");  // another set: another CA
    const std::string ca = "openssl ca -batch -config " + s + "/ca/openssl.cnf ";
    ASSERT_EQ(sh("openssl req -new -key " + s + "/operator/key.pem -subj '/O=Formation Flying/CN=operator' -out " + set_ +
                 "/future.csr 2>/dev/null && " + ca + "-extensions leaf -notext -startdate $(date -u -d '+2 days' +%Y%m%d%H%M%SZ)" +
                 " -enddate $(date -u -d '+5 days' +%Y%m%d%H%M%SZ) -in " + set_ + "/future.csr -out " + set_ + "/future.pem 2>/dev/null"),
              "0");
    ASSERT_EQ(sh(ca + "-gencrl -crl_lastupdate $(date -u -d '-40 days' +%Y%m%d%H%M%SZ) -crl_nextupdate $(date -u -d '-10 days' "
                      "+%Y%m%d%H%M%SZ) -out " + set_ + "/expired-crl.pem 2>/dev/null"),
              "0");
  }
  static void TearDownTestSuite() { (void)std::system(("rm -rf '" + set_ + "'").c_str()); }

  void SetUp() override {
    char tmpl[] = "/tmp/fsw-transport-security-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    // The identity (CA, certificate, key, CRL) is the set's operator's: the check verifies it.
    // Of the rest the check asks only that each file exists, is readable and is not empty (the
    // contents are Cyclone's to judge): placeholders.
    use("ca.pem", "set/identity_ca.pem");
    identity("set/operator/cert.pem", "set/operator/key.pem", "set/crl.pem");
    for (const char* f : {"pca.pem", "gov.p7s", "perm.p7s"}) {
      std::ofstream(dir_ + "/" + f) << kPlaceholder;
    }
  }
  void TearDown() override { (void)std::system(("rm -rf '" + dir_ + "'").c_str()); }
  void identity(const std::string& cert, const std::string& key, const std::string& crl) const {
    use("cert.pem", cert);
    use("key.pem", key);
    use("crl.pem", crl);
  }
  // Puts the suite's file from (relative to the suite's folder) in place as name.
  void use(const char* name, const std::string& from) const {
    ASSERT_EQ(sh("cp '" + set_ + "/" + from + "' '" + dir_ + "/" + name + "'"), "0") << from;
  }

  std::string security(const std::string& auth_library = "", const std::string& crl = "crl.pem") const {
    return "<Security><Authentication>" + auth_library + "<IdentityCA>file:" + dir_ + "/ca.pem</IdentityCA>" +
           "<IdentityCertificate>file:" + dir_ + "/cert.pem</IdentityCertificate><PrivateKey>file:" + dir_ +
           "/key.pem</PrivateKey><CRL>file:" + dir_ + "/" + crl + "</CRL></Authentication>" +
           "<Cryptographic/><AccessControl><PermissionsCA>file:" + dir_ + "/pca.pem</PermissionsCA>" +
           "<Governance>file:" + dir_ + "/gov.p7s</Governance><Permissions>file:" + dir_ +
           "/perm.p7s</Permissions></AccessControl></Security>";
  }
  static bool check(const std::string& uri, std::string* error, fd::TransportSecurity* ts = nullptr) {
    fd::TransportSecurity local{};
    return fd::check_transport_security(uri.c_str(), ts != nullptr ? ts : &local, error);
  }
  std::string dir_;
  static std::string set_;
};

std::string transport_security_config::set_;

}  // namespace

TEST_F(transport_security_config, CompleteSectionWithCycloneDefaultPluginsIsAccepted) {
  std::string error;
  fd::TransportSecurity ts{};
  ASSERT_TRUE(check("<CycloneDDS><Domain>" + security() + "</Domain></CycloneDDS>", &error, &ts)) << error;
  EXPECT_TRUE(ts.present);
  EXPECT_EQ(ts.crl_path, dir_ + "/crl.pem");  // the file the bridge thread watches
}

TEST_F(transport_security_config, NoSectionOrOnlyACommentedOneIsRefused) {
  std::string error;
  EXPECT_FALSE(check("<CycloneDDS><Domain/></CycloneDDS>", &error));
  EXPECT_NE(error.find("has no <Security> section"), std::string::npos) << error;
  EXPECT_FALSE(check("<CycloneDDS><!-- " + security() + " --></CycloneDDS>", &error));
  EXPECT_NE(error.find("has no <Security> section"), std::string::npos) << error;
  EXPECT_FALSE(check("", &error));
}

TEST_F(transport_security_config, UnreadableConfigurationFileIsRefused) {
  std::string error;
  EXPECT_FALSE(check("file://" + dir_ + "/no-such.xml", &error));
  EXPECT_NE(error.find("cannot read the Cyclone configuration file " + dir_ + "/no-such.xml"), std::string::npos) << error;
}

TEST_F(transport_security_config, MissingOrEmptyCredentialIsNamed) {
  std::string error;
  EXPECT_FALSE(check(security("", "gone.pem"), &error));
  EXPECT_NE(error.find("CRL " + dir_ + "/gone.pem is missing, unreadable or empty"), std::string::npos) << error;
  std::ofstream(dir_ + "/key.pem", std::ios::trunc).close();  // empty private key
  EXPECT_FALSE(check(security(), &error));
  EXPECT_NE(error.find("PrivateKey " + dir_ + "/key.pem"), std::string::npos) << error;
  use("key.pem", "set/operator/key.pem");
  std::string no_gov = security();
  no_gov.erase(no_gov.find("<Governance>"), no_gov.find("</Governance>") + 13 - no_gov.find("<Governance>"));
  EXPECT_FALSE(check(no_gov, &error));
  EXPECT_NE(error.find("<Governance> missing"), std::string::npos) << error;
}

TEST_F(transport_security_config, PluginThatDoesNotLoadIsNamed) {
  std::string error;
  EXPECT_FALSE(check(security("<Library path=\"dds_security_nonexistent\"/>"), &error));
  EXPECT_NE(error.find("Authentication plugin 'dds_security_nonexistent' cannot be loaded"), std::string::npos) << error;
  // The real plugin, but an init function it does not have.
  EXPECT_FALSE(check(security("<Library path=\"dds_security_auth\" initFunction=\"init_nothing\"/>"), &error));
  EXPECT_NE(error.find("has no init_nothing"), std::string::npos) << error;
}

TEST_F(transport_security_config, TheLastSectionOfTheListCounts) {
  // Cyclone merges the list in order: a later, broken section overrides an earlier good one.
  std::string error;
  EXPECT_FALSE(check(security() + "," + security("", "gone.pem"), &error));
  EXPECT_TRUE(check(security("", "gone.pem") + "," + security(), &error)) << error;
}

// The identity as Cyclone's authentication plugin judges it, each refusal with its reason (Cyclone
// itself says only that the participant could not be created).
TEST_F(transport_security_config, IdentityRefusalsNameTheirReason) {
  const std::string uri = "<CycloneDDS><Domain>" + security() + "</Domain></CycloneDDS>";
  std::string error;
  struct Case {
    const char* name;
    const char* cert;
    const char* key;
    const char* crl;
    const char* reason;
  };
  const Case cases[] = {
      {"expired certificate", "set/expired/cert.pem", "set/expired/key.pem", "set/crl.pem", "certificate has expired (not after "},
      {"not yet valid", "future.pem", "set/operator/key.pem", "set/crl.pem", "certificate is not yet valid (not before "},
      {"another CA's certificate", "other/operator/cert.pem", "other/operator/key.pem", "set/crl.pem",
       "not issued by this IdentityCA"},
      {"revoked", "set/revoked/cert.pem", "set/revoked/key.pem", "set/crl.pem", "certificate revoked"},
      {"expired CRL", "set/operator/cert.pem", "set/operator/key.pem", "expired-crl.pem", "CRL has expired (next update was "},
      {"another CA's CRL", "set/operator/cert.pem", "set/operator/key.pem", "other/crl.pem", "the CRL is not the IdentityCA's"},
      {"another participant's key", "set/operator/cert.pem", "set/viewer/key.pem", "set/crl.pem",
       "does not belong to IdentityCertificate"},
  };
  for (const Case& c : cases) {
    identity(c.cert, c.key, c.crl);
    EXPECT_FALSE(check(uri, &error)) << c.name;
    EXPECT_NE(error.find(c.reason), std::string::npos) << c.name << ": " << error;
  }
  identity("set/operator/cert.pem", "set/operator/key.pem", "set/crl.pem");
  std::ofstream(dir_ + "/crl.pem", std::ios::trunc) << "-----BEGIN X509 CRL-----\nMIIB\n";  // truncated
  EXPECT_FALSE(check(uri, &error));
  EXPECT_NE(error.find("CRL " + dir_ + "/crl.pem is not a PEM CRL"), std::string::npos) << error;
  use("crl.pem", "set/crl.pem");
  EXPECT_TRUE(check(uri, &error)) << error;
}

// Every key of the file retired (by RETIRE_KEY, persisted) is a lock-out: the fsw starts but
// says so, as loudly as for a lost anti-replay state (it used to start silent, refusing each
// command "command key retired").
TEST_F(transport_security_config, EveryKeyRetiredIsAnnouncedAtStart) {
  const std::string keys = dir_ + "/command_keys";
  const std::string state = dir_ + "/auth.state";
  std::ofstream(keys) << "7 " << std::string(64, 'a') << "\n8 " << std::string(64, 'b') << "\n";
  ASSERT_EQ(::chmod(keys.c_str(), 0600), 0);
  fd::LinkSecurityOptions o{};
  o.command_keys = keys;
  o.auth_state = state;
  o.auth_state_init = true;
  o.insecure_transport = true;
  std::string error, warning;
  {
    fsw::security::CommandAuthenticator a;
    fd::BridgeConfig cfg{};
    ASSERT_TRUE(fd::setup_link_security(o, &a, &cfg, &error, &warning)) << error;
    EXPECT_EQ(warning, "");
    EXPECT_EQ(a.retire(8), fsw::interfaces::RejectReason::kNone);  // 7 is left
  }
  std::ofstream(keys, std::ios::trunc) << "8 " << std::string(64, 'b') << "\n";  // 7 taken out of the file
  fsw::security::CommandAuthenticator b;
  fd::BridgeConfig cfg{};
  ASSERT_TRUE(fd::setup_link_security(o, &b, &cfg, &error, &warning)) << error;
  EXPECT_EQ(b.active_keys(), 0u);
  EXPECT_EQ(warning, "every command key in " + keys + " is retired: add a new one (docs/ground.md \"Rotation\")");
}
