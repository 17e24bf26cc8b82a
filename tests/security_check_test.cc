// The DDS Security credentials (dds/security_credentials.h, dds/security_check.h): what
// writeSwarmCredentials makes passes the check, and every way a drone's credentials can be bad
// (made with the openssl command as an operator would: expired and not-yet-valid certificates, a
// key of another drone, another swarm's CA, unsigned or foreign-signed or expired permissions,
// a domain not covered) is found, for that drone only, with the reason.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "cli_test_util.h"
#include "swarmplan/common/check.h"
#include "swarmplan/dds/security.h"
#include "swarmplan/dds/security_check.h"
#include "swarmplan/dds/security_credentials.h"

namespace swarmplan::testing {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kIds = {"drone_0", "drone_1", "drone_2", "recorder"};

/// Fresh credentials for kIds (with the CA's key, for the openssl commands below).
std::string freshCredentials(const std::string& name, dds::CredentialOptions o = {}) {
  const std::string d = tempDir(fmt::format("check_{}_{}", name, getpid()));
  dds::writeSwarmCredentials(d, kIds, o);
  return d;
}

void sh(const std::string& cmd) {
  const CliResult r = runShell("cd /tmp && " + cmd + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << cmd << "\n" << r.output;
}

/// The problems as "identity: reason" lines, for the failure messages.
std::string text(const std::vector<dds::CredentialProblem>& ps) {
  std::string t;
  for (const auto& p : ps) t += fmt::format("{}: {}\n", p.identity, p.reason);
  return t;
}

/// Exactly one problem, of `identity`, whose reason holds every piece of `expected`.
void expectOnly(const std::vector<dds::CredentialProblem>& ps, const std::string& identity,
                const std::vector<std::string>& expected) {
  ASSERT_EQ(ps.size(), 1u) << text(ps);
  EXPECT_EQ(ps[0].identity, identity) << text(ps);
  for (const auto& e : expected)
    EXPECT_NE(ps[0].reason.find(e), std::string::npos) << e << "\n" << text(ps);
}

/// A certificate for drone_0's key signed by `d`'s CA with `openssl ca`, valid from `start` to
/// `end` (YYYYMMDDHHMMSSZ).
void opensslCaCert(const std::string& d, const std::string& start, const std::string& end) {
  const std::string ca = d + "/openssl_ca";
  fs::create_directories(ca);
  std::ofstream(ca + "/index.txt");
  std::ofstream(ca + "/serial") << "1000\n";
  std::ofstream(ca + "/ca.cnf") << fmt::format(
      "[ca]\ndefault_ca = d\n[d]\ndatabase = {0}/index.txt\nnew_certs_dir = {0}\nserial = "
      "{0}/serial\ndefault_md = sha256\npolicy = p\n[p]\norganizationName = supplied\ncommonName "
      "= supplied\n",
      ca);
  sh(
      fmt::format("openssl req -new -key {0}/drone_0/key.pem -subj /O=swarmplan/CN=drone_0 -out "
                  "{1}/d0.csr",
                  d, ca));
  sh(
      fmt::format("openssl ca -batch -config {0}/ca.cnf -cert {1}/ca.pem -keyfile {1}/ca_key.pem "
                  "-in {0}/d0.csr -out {1}/drone_0/cert.pem -startdate {2} -enddate {3} -notext",
                  ca, d, start, end));
}

TEST(SecurityCredentials, FreshCredentialsPassTheCheck) {
  const std::string d = freshCredentials("fresh");
  EXPECT_EQ(text(dds::checkCredentials(d, kIds, 0)), "");
  EXPECT_EQ(text(dds::checkCredentials(d, kIds, 230)), "");
  // As openssl sees them: each certificate chains to the CA, each key is its certificate's.
  for (const auto& id : kIds) {
    sh(fmt::format("openssl verify -CAfile {0}/ca.pem {0}/{1}/cert.pem", d, id));
    sh(
        fmt::format("test \"$(openssl pkey -in {0}/{1}/key.pem -pubout)\" = \"$(openssl x509 -in "
                    "{0}/{1}/cert.pem -pubkey -noout)\"",
                    d, id));
    EXPECT_EQ(fs::status(fmt::format("{}/{}/key.pem", d, id)).permissions() & fs::perms::all,
              fs::perms::owner_read | fs::perms::owner_write);
  }
  EXPECT_EQ(fs::status(d + "/ca_key.pem").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
}

TEST(SecurityCredentials, ThrowawayCredentialsKeepNoCaKey) {
  const std::string d = freshCredentials("throwaway");  // with a CA key, then remade without
  ASSERT_TRUE(fs::exists(d + "/ca_key.pem"));
  dds::CredentialOptions o;
  o.keep_ca_key = false;
  dds::writeSwarmCredentials(d, kIds, o);
  EXPECT_FALSE(fs::exists(d + "/ca_key.pem")) << "the earlier CA's key is left";
  EXPECT_EQ(text(dds::checkCredentials(d, kIds, 0)), "");
}

TEST(SecurityCredentials, HundredDronesAreMadeQuickly) {
  // One pass in this process (no openssl process per file): 100 drones in well under a second
  // here (0.1 s measured; 5.8 s with four openssl commands per identity). Bound loose for
  // sanitizer builds and a loaded machine.
  std::vector<std::string> ids;
  for (int i = 0; i < 100; ++i) ids.push_back(dds::droneIdentity(i));
  const std::string d = tempDir(fmt::format("check_hundred_{}", getpid()));
  const auto t0 = std::chrono::steady_clock::now();
  dds::writeSwarmCredentials(d, ids);
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_EQ(text(dds::checkCredentials(d, ids, 0)), "");
  const auto t2 = std::chrono::steady_clock::now();
  const double made = std::chrono::duration<double>(t1 - t0).count();
  const double checked = std::chrono::duration<double>(t2 - t1).count();
  EXPECT_LT(made + checked, 5.0);
  std::cout << "100 drones' credentials made in " << made << " s, checked in " << checked << " s\n";
}

TEST(SecurityCredentials, MissingFilesAreNamed) {
  const std::string d = freshCredentials("missing");
  fs::remove(d + "/drone_1/permissions.p7s");
  expectOnly(dds::checkCredentials(d, kIds, 0), "drone_1",
             {d + "/drone_1/permissions.p7s", "missing", "swarmplan security init"});
  const auto none = dds::checkCredentials(d + "/nowhere", {"drone_0"}, 0);
  ASSERT_FALSE(none.empty());
  EXPECT_EQ(none[0].identity, "");
  EXPECT_NE(none[0].reason.find("ca.pem: missing"), std::string::npos) << text(none);
}

TEST(SecurityCredentials, ExpiredCertificateMadeWithOpensslIsRefused) {
  const std::string d = freshCredentials("expired");
  sh(
      fmt::format("openssl req -new -key {0}/drone_1/key.pem -subj /O=swarmplan/CN=drone_1 -out "
                  "{0}/d1.csr && openssl x509 -req -in {0}/d1.csr -CA {0}/ca.pem -CAkey "
                  "{0}/ca_key.pem -days -1 -out {0}/drone_1/cert.pem",
                  d));
  expectOnly(dds::checkCredentials(d, kIds, 0), "drone_1", {d + "/drone_1/cert.pem", "expired on"});
}

TEST(SecurityCredentials, CertificateNotYetValidIsRefused) {
  const std::string d = freshCredentials("future");
  opensslCaCert(d, "20400101000000Z", "20410101000000Z");
  expectOnly(dds::checkCredentials(d, kIds, 0), "drone_0",
             {d + "/drone_0/cert.pem", "not valid before 2040-01-01 00:00:00 UTC"});
}

TEST(SecurityCredentials, KeyOfAnotherDroneIsRefused) {
  const std::string d = freshCredentials("wrong_key");
  fs::copy_file(d + "/drone_2/key.pem", d + "/drone_0/key.pem",
                fs::copy_options::overwrite_existing);
  expectOnly(dds::checkCredentials(d, kIds, 0), "drone_0",
             {d + "/drone_0/key.pem", "not the key of " + d + "/drone_0/cert.pem"});
}

TEST(SecurityCredentials, GarbageKeyIsRefused) {
  const std::string d = freshCredentials("garbage_key");
  std::ofstream(d + "/recorder/key.pem", std::ios::trunc) << "not a key\n";
  expectOnly(dds::checkCredentials(d, kIds, 0), "recorder",
             {d + "/recorder/key.pem", "not a readable private key"});
  EXPECT_EQ(dds::identityLabel("recorder"), "the recorder");
  EXPECT_EQ(dds::identityLabel("drone_12"), "drone 12");
}

TEST(SecurityCredentials, IdentityOfAnotherSwarmIsRefused) {
  // Drone 2's certificate and key from another swarm's CA (a consistent pair, and its
  // permissions too): not signed by this swarm's CA.
  const std::string d = freshCredentials("this_swarm");
  const std::string other = freshCredentials("other_swarm");
  for (const char* f : {"cert.pem", "key.pem"}) {
    fs::copy_file(fmt::format("{}/drone_2/{}", other, f), fmt::format("{}/drone_2/{}", d, f),
                  fs::copy_options::overwrite_existing);
  }
  expectOnly(dds::checkCredentials(d, kIds, 0), "drone_2",
             {d + "/drone_2/cert.pem", "not signed by the swarm CA " + d + "/ca.pem"});
  // Permissions signed by the other CA.
  const std::string d2 = freshCredentials("this_swarm_perms");
  fs::copy_file(other + "/drone_1/permissions.p7s", d2 + "/drone_1/permissions.p7s",
                fs::copy_options::overwrite_existing);
  expectOnly(dds::checkCredentials(d2, kIds, 0), "drone_1",
             {d2 + "/drone_1/permissions.p7s", "signature does not verify against the swarm CA"});
}

TEST(SecurityCredentials, UnsignedOrOtherDronesPermissionsAreRefused) {
  const std::string d = freshCredentials("perms");
  fs::copy_file(d + "/drone_0/permissions.xml", d + "/drone_0/permissions.p7s",
                fs::copy_options::overwrite_existing);  // the XML, not signed
  fs::copy_file(d + "/drone_2/permissions.p7s", d + "/drone_1/permissions.p7s",
                fs::copy_options::overwrite_existing);  // drone 2's grant
  const auto ps = dds::checkCredentials(d, kIds, 0);
  ASSERT_EQ(ps.size(), 2u) << text(ps);
  EXPECT_EQ(ps[0].identity, "drone_0");
  EXPECT_NE(ps[0].reason.find("not an S/MIME signed document"), std::string::npos) << text(ps);
  EXPECT_EQ(ps[1].identity, "drone_1");
  EXPECT_NE(ps[1].reason.find("no grant for the certificate's subject CN=drone_1,O=swarmplan "
                              "(grants: CN=drone_2,O=swarmplan)"),
            std::string::npos)
      << text(ps);
}

TEST(SecurityCredentials, ExpiredPermissionsSignedWithOpensslAreRefused) {
  const std::string d = freshCredentials("perms_expired");
  const std::string xml = readAll(d + "/drone_2/permissions.xml");
  const std::size_t a = xml.find("<not_after>") + 11;
  std::string old = xml;
  old.replace(a, xml.find("</not_after>") - a, "2020-01-01T00:00:00");
  std::ofstream(d + "/drone_2/permissions.xml", std::ios::trunc) << old;
  sh(
      fmt::format("openssl smime -sign -text -in {0}/drone_2/permissions.xml -out "
                  "{0}/drone_2/permissions.p7s -signer {0}/ca.pem -inkey {0}/ca_key.pem",
                  d));
  expectOnly(dds::checkCredentials(d, kIds, 0), "drone_2",
             {d + "/drone_2/permissions.p7s", "expired on 2020-01-01T00:00:00 UTC"});
}

TEST(SecurityCredentials, DomainOutsideGovernanceAndPermissionsIsRefused) {
  dds::CredentialOptions o;
  o.min_domain = 0;
  o.max_domain = 3;
  const std::string d = freshCredentials("domains", o);
  EXPECT_EQ(text(dds::checkCredentials(d, kIds, 3)), "");
  const auto ps = dds::checkCredentials(d, {"drone_0"}, 4);
  ASSERT_EQ(ps.size(), 2u) << text(ps);
  EXPECT_EQ(ps[0].identity, "");
  EXPECT_NE(ps[0].reason.find("governance.p7s: no domain rule covers DDS domain 4"),
            std::string::npos)
      << text(ps);
  EXPECT_NE(ps[1].reason.find("permissions.p7s: no allow rule for DDS domain 4"), std::string::npos)
      << text(ps);
}

TEST(SecurityCredentials, ExpiredCaIsSaidOnce) {
  const std::string d = freshCredentials("ca_expired");
  const std::time_t later = std::time(nullptr) + 20L * 365 * 86400;  // past the 10 years
  const auto ps = dds::checkCredentials(d, kIds, 0, later);
  ASSERT_EQ(ps.size(), 1u) << text(ps);
  EXPECT_EQ(ps[0].identity, "");
  EXPECT_NE(ps[0].reason.find("ca.pem: the swarm CA is expired on"), std::string::npos) << text(ps);
  EXPECT_EQ(dds::identityLabel(""), "the swarm");
}

TEST(SecurityCredentials, RequireListsEveryFailingDrone) {
  const std::string d = freshCredentials("require");
  std::ofstream(d + "/drone_0/key.pem", std::ios::trunc) << "x\n";
  fs::remove(d + "/drone_2/cert.pem");
  try {
    dds::requireValidCredentials(d, kIds, 0, "refused:");
    FAIL() << "accepted";
  } catch (const UsageError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find("refused:\n  drone 0: " + d + "/drone_0/key.pem: not a readable private key"),
              0u)
        << m;
    EXPECT_NE(m.find("\n  drone 2: " + d + "/drone_2/cert.pem: missing"), std::string::npos) << m;
    EXPECT_EQ(m.find("drone 1"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace swarmplan::testing
