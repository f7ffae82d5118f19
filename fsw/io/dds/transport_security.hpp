// What the Cyclone DDS configuration (CYCLONEDDS_URI) says about DDS Security, checked without
// creating any DDS entity or thread, so that a secure ground link can refuse to start before
// anything runs (fail closed, docs/ground.md "Security"). Initialisation only (allocates).
//
// Cyclone 0.10 reads CYCLONEDDS_URI as comma-separated file URIs and/or XML fragments; later
// settings override earlier ones. The check takes the last <Security> (or <DDSSecurity>)
// section outside XML comments and requires, as Cyclone does to create a secured participant:
//   - the three plugin libraries (Authentication, Cryptographic, AccessControl <Library>, or
//     Cyclone's defaults), each loaded with Cyclone's own loader (ddsrt_dlopen, the same search
//     path as the participant's) and its init and finalize functions found;
//   - IdentityCA, IdentityCertificate, PrivateKey, PermissionsCA, Governance, Permissions and,
//     for revocation, the CRL: each given, and each "file:" one readable and not empty.
//   - (file: credentials) the identity as Cyclone's authentication plugin will judge it: the
//     certificate issued by the IdentityCA, within its validity dates, not revoked by a CRL that
//     is the CA's, well formed and not expired, and the PrivateKey the certificate's. Each
//     refusal names its reason and dates (Cyclone itself only fails the participant's creation).
// Not checked: governance and permissions signatures (Cyclone validates them when the
// participant is created; a failure there is a failed start), a <Domain id> other than the one used.
#pragma once

#include <string>

namespace fsw::io::dds {

struct TransportSecurity {
  bool present = false;  // a <Security> section exists (complete or not)
  std::string crl_path;  // the CRL's file ("file:" URI without the scheme); empty if none
};

// True if the configuration secures the link (everything above present and usable). False with
// *error naming the first thing missing or unusable (the file, the element, the library).
bool check_transport_security(const char* cyclonedds_uri, TransportSecurity* out, std::string* error);

}  // namespace fsw::io::dds
