#pragma once
// CLI commands for DDS Security: `cairn security init DIR`, `cairn security add NAME --role ROLE`.
#include <optional>
#include <string>

namespace cairn::app {

struct SecurityArgs {
  std::string dir = "security";  // init: the folder made; add: the folder of an earlier init
  std::string name;              // add: the new participant
  std::string role;              // add: server | operator | sensor | viewer
  int days = 3650;               // certificate and permission validity
  bool replace = false;          // add: issue anew over an existing participant's folder
};
int RunSecurityInit(const SecurityArgs& args);
int RunSecurityAdd(const SecurityArgs& args);

/// The certificate subject of participant NAME, as its permissions document names it.
std::string SubjectOf(const std::string& name);
/// Issues participant NAME with ROLE in DIR (an initialised folder): key, certificate signed by the
/// identity CA, permissions signed by the permissions CA, copies of the CA certificates and the
/// governance document. The reason when it cannot.
std::optional<std::string> AddParticipant(const std::string& dir, const std::string& name, const std::string& role,
                                          int days);

}  // namespace cairn::app
