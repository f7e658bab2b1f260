// `cairn security init DIR` / `cairn security add NAME --role ROLE --dir DIR`: a working DDS
// Security setup made with the `openssl` tool (docs/security.md). Nothing here is a home-made
// scheme: PKI-DH certificates, an OMG governance document and permissions documents, S/MIME-signed
// by the permissions CA, exactly what Fast DDS's builtin plugins read.
#include "security_commands.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "cairn/services/dds_security.h"
#include "report.h"

extern char** environ;

namespace cairn::app {
namespace {

namespace fs = std::filesystem;
constexpr int kExitOk = 0, kExitFail = 1;

// Topics each role may publish and subscribe (fnmatch patterns, as the OMG permissions schema).
// ROS 2 topics are granted by their DDS names, as SROS2 writes them (rt/<topic>): cairnd --ros2
// reads any (its --ros2-clouds are the operator's choice) and writes the map topics; a sensor
// writes /cloud_in and /tf, /tf_static; a viewer reads the map topics. "{name}" is the participant's
// own name: an operator or viewer reads only its own reply topics (cairn/<query>/reply/<name>/<its
// GUID prefix>), never another's nor the shared one, so operators are kept apart by access control
// (docs/security.md, "Operators kept apart"); a sensor its own acknowledgement topics, and the shared
// one, where cairnd answers until it has made its own.
struct Role {
  const char* name;
  std::vector<const char*> publish, subscribe;
};
const std::vector<Role>& Roles() {
  static const std::vector<Role> roles = {
      {"server",
       {"cairn/*", "rt/octomap_binary", "rt/octomap_full", "rt/projected_map", "rt/occupied_cells_vis_array"},
       {"cairn/*", "rt/*"}},
      {"operator",
       {"cairn/world/craters", "cairn/*/request"},
       {"cairn/*/reply/{name}/*", "cairn/world/*", "cairn/tracks"}},
      {"sensor",
       {"cairn/sensors/pointcloud", "cairn/sensors/stereo", "cairn/sensors/ultrasonic", "cairn/sensors/skin",
        "cairn/sensors/track_points", "rt/cloud_in", "rt/tf", "rt/tf_static"},
       {"cairn/sensors/ack", "cairn/sensors/ack/{name}/*"}},
      {"viewer",
       {"cairn/*/request"},
       {"cairn/*/reply/{name}/*", "cairn/world/map_updates", "cairn/world/craters", "cairn/world/craters_ack",
        "cairn/tracks", "rt/octomap_binary", "rt/octomap_full", "rt/projected_map", "rt/occupied_cells_vis_array"}},
  };
  return roles;
}

// Runs openssl without a shell; its output only when it fails.
std::optional<std::string> Openssl(const std::vector<std::string>& args) {
  char log_path[] = "/tmp/cairn-openssl-XXXXXX";
  const int log = mkstemp(log_path);
  if (log < 0) return std::string("cannot create a temporary file");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, log, 1);
  posix_spawn_file_actions_adddup2(&actions, log, 2);
  std::vector<std::string> all = {"openssl"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "openssl", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  if (spawned == 0) waitpid(pid, &status, 0);
  ::close(log);
  std::ifstream in(log_path);
  std::stringstream text;
  text << in.rdbuf();
  ::unlink(log_path);
  if (spawned != 0) return std::string("cannot run openssl (Debian package openssl)");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string cmd;
    for (const auto& a : all) cmd += (cmd.empty() ? "" : " ") + a;
    return cmd + " failed: " + text.str();
  }
  return std::nullopt;
}

std::optional<std::string> WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) return "cannot write " + path.string();
  return std::nullopt;
}

std::string UtcStamp(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%S", &tm);
  return b;
}

const char* kXmlHead =
    "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
    "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_%s.xsd\">\n";

std::string Head(const char* schema) {
  char b[400];
  std::snprintf(b, sizeof b, kXmlHead, schema);
  return b;
}

// Domains 0-230: every domain Cairn can use but 231 and 232, which Cyclone DDS 0.10's access-control
// parser refuses ("Can not parse governance file"); a document every vendor reads is worth more
// than two domains. Unauthenticated participants refused; discovery and liveliness
// protected; every topic's data encrypted and access-controlled.
std::string Governance() {
  return Head("governance") + R"(  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string Permissions(const std::string& name, const Role& role, int days) {
  const auto now = std::chrono::system_clock::now();
  std::string topics_pub, topics_sub;
  const auto named = [&](std::string t) {
    if (const auto at = t.find("{name}"); at != std::string::npos) t.replace(at, 6, name);
    return "          <topic>" + t + "</topic>\n";
  };
  for (const char* t : role.publish) topics_pub += named(t);
  for (const char* t : role.subscribe) topics_sub += named(t);
  return Head("permissions") + "  <permissions>\n    <grant name=\"" + name + "\">\n" +
         "      <subject_name>" + SubjectOf(name) + "</subject_name>\n" +
         "      <validity><not_before>" + UtcStamp(now - std::chrono::hours(1)) + "</not_before><not_after>" +
         UtcStamp(now + std::chrono::hours(24) * days) + "</not_after></validity>\n" +
         "      <allow_rule>\n        <domains><id_range><min>0</min><max>230</max></id_range></domains>\n" +
         "        <publish><topics>\n" + topics_pub + "        </topics></publish>\n" +
         "        <subscribe><topics>\n" + topics_sub + "        </topics></subscribe>\n" +
         "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
}

std::optional<std::string> MakeCa(const fs::path& ca, const std::string& stem, const std::string& cn, int days) {
  if (fs::exists(ca / (stem + ".pem")) && fs::exists(ca / (stem + ".key"))) return std::nullopt;  // a site CA, kept
  if (auto e = Openssl({"req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-sha256",
                        "-keyout", (ca / (stem + ".key")).string(), "-out", (ca / (stem + ".pem")).string(), "-days",
                        std::to_string(days), "-subj", "/O=Cairn/CN=" + cn}))
    return e;
  fs::permissions(ca / (stem + ".key"), fs::perms::owner_read | fs::perms::owner_write);
  return std::nullopt;
}

std::optional<std::string> Sign(const fs::path& ca, const fs::path& xml, const fs::path& p7s) {
  return Openssl({"smime", "-sign", "-text", "-in", xml.string(), "-out", p7s.string(), "-signer",
                  (ca / "permissions_ca.pem").string(), "-inkey", (ca / "permissions_ca.key").string()});
}

}  // namespace

std::string SubjectOf(const std::string& name) { return "CN=" + name + ",O=Cairn"; }

std::optional<std::string> AddParticipant(const std::string& dir, const std::string& name, const std::string& role_name,
                                          int days) {
  if (!services::IsParticipantName(name) || name == "ca")
    return "participant name must be 1-64 of [A-Za-z0-9_-] and not \"ca\", got \"" + name + "\"";
  const Role* role = nullptr;
  for (const auto& r : Roles())
    if (role_name == r.name) role = &r;
  if (!role) return "unknown role \"" + role_name + "\" (server, operator, sensor, viewer)";
  const fs::path ca = fs::path(dir) / "ca", out = fs::path(dir) / name;
  for (const char* f : {"identity_ca.pem", "identity_ca.key", "permissions_ca.pem", "permissions_ca.key", "governance.p7s"})
    if (!fs::exists(ca / f)) return (ca / f).string() + " is missing: run `cairn security init " + dir + "` first";
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) return "cannot create " + out.string() + ": " + ec.message();
  fs::permissions(out, fs::perms::owner_all, ec);
  std::random_device rd;
  const std::string serial = std::to_string((uint64_t(rd()) << 31) ^ rd());
  if (auto e = Openssl({"req", "-new", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
                        (out / "key.pem").string(), "-out", (out / "cert.csr").string(), "-subj", "/O=Cairn/CN=" + name}))
    return e;
  fs::permissions(out / "key.pem", fs::perms::owner_read | fs::perms::owner_write);
  if (auto e = Openssl({"x509", "-req", "-in", (out / "cert.csr").string(), "-CA", (ca / "identity_ca.pem").string(),
                        "-CAkey", (ca / "identity_ca.key").string(), "-set_serial", serial, "-sha256", "-days",
                        std::to_string(days), "-out", (out / "cert.pem").string()}))
    return e;
  fs::remove(out / "cert.csr", ec);
  if (auto e = WriteText(out / "permissions.xml", Permissions(name, *role, days))) return e;
  if (auto e = Sign(ca, out / "permissions.xml", out / "permissions.p7s")) return e;
  for (const char* f : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"})
    fs::copy_file(ca / f, out / f, fs::copy_options::overwrite_existing, ec);
  if (ec) return "cannot copy the CA files into " + out.string() + ": " + ec.message();
  if (Status e = services::CheckSecurityFiles(services::SecurityFilesIn(out.string())); !e.ok()) return "made, but refused: " + e.message();
  return std::nullopt;
}

int RunSecurityInit(const SecurityArgs& a) {
  const fs::path ca = fs::path(a.dir) / "ca";
  std::error_code ec;
  fs::create_directories(ca, ec);
  if (ec) return ReportFailure("cannot create " + ca.string() + ": " + ec.message(), kExitFail);
  fs::permissions(ca, fs::perms::owner_all, ec);
  if (auto e = MakeCa(ca, "identity_ca", "Cairn identity CA", a.days)) return ReportFailure(*e, kExitFail);
  if (auto e = MakeCa(ca, "permissions_ca", "Cairn permissions CA", a.days)) return ReportFailure(*e, kExitFail);
  if (auto e = WriteText(ca / "governance.xml", Governance())) return ReportFailure(*e, kExitFail);
  if (auto e = Sign(ca, ca / "governance.xml", ca / "governance.p7s")) return ReportFailure(*e, kExitFail);
  Report report;
  report["dir"] = a.dir;
  report["participants"] = nlohmann::json::array();
  for (const auto& role : Roles()) {
    if (auto e = AddParticipant(a.dir, role.name, role.name, a.days)) return ReportFailure(*e, kExitFail);
    report["participants"].push_back({{"name", role.name}, {"role", role.name}, {"dir", (fs::path(a.dir) / role.name).string()}});
    report.Say("%s/%s: role %s\n", a.dir.c_str(), role.name, role.name);
  }
  return report.Done(kExitOk);
}

int RunSecurityAdd(const SecurityArgs& a) {
  // Issuing over an existing participant replaces its key and permissions (even its role): not
  // without being asked. `security add server --role operator` used to do it silently.
  const fs::path existing = fs::path(a.dir) / a.name;
  std::error_code ec;
  if (!a.replace && (fs::exists(existing / "key.pem", ec) || fs::exists(existing / "permissions.p7s", ec)))
    return ReportFailure(existing.string() + " already holds participant \"" + a.name +
                             "\"; give --replace to issue it anew (a new key, certificate and permissions as " +
                             a.role + ")",
                         kExitFail);
  if (auto e = AddParticipant(a.dir, a.name, a.role, a.days)) return ReportFailure(*e, kExitFail);
  Report report;
  report["name"] = a.name;
  report["role"] = a.role;
  report["dir"] = (fs::path(a.dir) / a.name).string();
  report.Say("%s/%s: role %s\n", a.dir.c_str(), a.name.c_str(), a.role.c_str());
  return report.Done(kExitOk);
}

}  // namespace cairn::app
