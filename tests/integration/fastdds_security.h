#pragma once
// Test-side DDS Security for participants made with Fast DDS directly (not through Cairn's code):
// the files of a participant folder `cairn security init/add` wrote, given to Fast DDS's builtin
// plugins as any secured DDS node would give them.
#include <filesystem>
#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace cairn::testing {

inline void UseBuiltinSecurity(const std::string& folder, eprosima::fastdds::dds::DomainParticipantQos* qos) {
  const std::string d = "file://" + std::filesystem::absolute(folder).string() + "/";
  auto& p = qos->properties().properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", d + "identity_ca.pem");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", d + "cert.pem");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", d + "key.pem");
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", d + "permissions_ca.pem");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", d + "governance.p7s");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", d + "permissions.p7s");
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace cairn::testing
