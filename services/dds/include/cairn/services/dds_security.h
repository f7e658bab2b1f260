#pragma once
// DDS Security (OMG DDS-Security 1.1, built into Debian's Fast DDS 2.9): the files of one
// participant, as `cairn security init` / `add` lay them out (docs/security.md), and the checks
// made before Fast DDS sees them — its builtin plugins refuse bad files too, but only with a log
// line and a participant that fails to be created.
#include <optional>
#include <string>

#include "cairn/common/result.h"

namespace cairn::services {

/// One participant's folder: DIR/NAME/{identity_ca.pem, permissions_ca.pem, governance.p7s,
/// cert.pem, key.pem, permissions.p7s}.
struct SecurityFiles {
  std::string identity_ca, permissions_ca, governance, certificate, private_key, permissions;
};
SecurityFiles SecurityFilesIn(const std::string& participant_dir);

/// A missing or unreadable file, a certificate not signed by the identity CA or outside its
/// validity, a private key that does not belong to the certificate, a governance or permissions
/// document whose S/MIME signature does not verify against the permissions CA, and, given a
/// `domain`, governance or permissions that name no range holding it: the reason, naming the file.
/// Ok when the set is usable.
Status CheckSecurityFiles(const SecurityFiles& files, std::optional<int> domain = std::nullopt);

/// A participant name `cairn security add` issues, and so a certificate's common name: 1-64 of
/// [A-Za-z0-9_-]. Such a name can stand in a topic name and in a permissions grant's pattern.
bool IsParticipantName(const std::string& name);

/// The subject of the PEM certificate at `path`, in RFC 2253 form ("CN=operator,O=Cairn").
Result<std::string> CertificateSubject(const std::string& path);

}  // namespace cairn::services
