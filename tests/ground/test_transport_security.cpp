// The start-up check of the ground link's DDS Security configuration (fail closed): what it
// accepts and what it refuses, on configurations written here (no DDS entity is created; the
// plugins are loaded with Cyclone's own loader, as the participant would). The end-to-end
// refusals of fsw and console are ground.security_fail_closed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "io/dds/transport_security.hpp"

namespace fd = fsw::io::dds;

namespace {

constexpr const char* kPlaceholder = "placeholder, not a credential\n";

class transport_security_config : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/fsw-transport-security-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    // The check asks only that each file exists, is readable and is not empty (the contents
    // are Cyclone's to judge): placeholders, no key material.
    for (const char* f : {"ca.pem", "cert.pem", "key.pem", "pca.pem", "gov.p7s", "perm.p7s", "crl.pem"}) {
      std::ofstream(dir_ + "/" + f) << kPlaceholder;
    }
  }
  void TearDown() override { (void)std::system(("rm -rf '" + dir_ + "'").c_str()); }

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
};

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
  std::ofstream(dir_ + "/key.pem") << kPlaceholder;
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
