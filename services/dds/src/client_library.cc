// libcairn_client.so: the typed DDS client, the messages and their JSON forms, for programs
// outside this tree (find_package(Cairn) -> Cairn::client). The code is Cairn's static libraries,
// linked whole; this file only gives the shared library its version.
namespace cairn::services {
extern "C" const char* cairn_client_version() { return "0.1.0"; }
}  // namespace cairn::services
