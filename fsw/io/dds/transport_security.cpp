#include "io/dds/transport_security.hpp"

#include <dds/ddsrt/dynlib.h>
#include <fcntl.h>
#include <openssl/bio.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace fsw::io::dds {

namespace {

// The configuration's text: every XML fragment and file of the list, in order.
bool read_config(const char* uri, std::string* text, std::string* error) {
  std::stringstream list(uri == nullptr ? "" : uri);
  std::string item;
  while (std::getline(list, item, ',')) {
    const std::size_t start = item.find_first_not_of(" \t\r\n");
    if (start == std::string::npos) continue;
    item.erase(0, start);
    if (item[0] == '<') {
      *text += item;
      continue;
    }
    std::string path = item;
    for (const char* prefix : {"file://", "file:"}) {
      if (path.rfind(prefix, 0) == 0) {
        path.erase(0, std::string(prefix).size());
        break;
      }
    }
    std::ifstream in(path);
    if (!in) {
      *error = "cannot read the Cyclone configuration file " + path;
      return false;
    }
    std::stringstream body;
    body << in.rdbuf();
    *text += body.str();
  }
  return true;
}

std::string strip_comments(const std::string& xml) {
  std::string out;
  std::size_t at = 0;
  while (at < xml.size()) {
    const std::size_t open = xml.find("<!--", at);
    if (open == std::string::npos) {
      out.append(xml, at, std::string::npos);
      break;
    }
    out.append(xml, at, open - at);
    const std::size_t close = xml.find("-->", open + 4);
    if (close == std::string::npos) break;  // unterminated comment: the rest is comment
    at = close + 3;
  }
  return out;
}

// The body of the last <tag ...>...</tag> in xml (empty if none; *found says whether it exists).
std::string last_element(const std::string& xml, const std::string& tag, bool* found, std::string* attrs = nullptr) {
  *found = false;
  std::size_t pos = xml.size();
  while (pos > 0) {
    const std::size_t open = xml.rfind("<" + tag, pos - 1);
    if (open == std::string::npos) return "";
    const char next = open + 1 + tag.size() < xml.size() ? xml[open + 1 + tag.size()] : '\0';
    if (next != '>' && next != ' ' && next != '/' && next != '\t' && next != '\n' && next != '\r') {
      pos = open;
      continue;
    }
    const std::size_t head_end = xml.find('>', open);
    if (head_end == std::string::npos) return "";
    *found = true;
    if (attrs != nullptr) *attrs = xml.substr(open + 1 + tag.size(), head_end - open - 1 - tag.size());
    if (xml[head_end - 1] == '/') return "";  // <tag .../>
    const std::size_t close = xml.find("</" + tag + ">", head_end);
    if (close == std::string::npos) return "";
    std::string body = xml.substr(head_end + 1, close - head_end - 1);
    const std::size_t b = body.find_first_not_of(" \t\r\n");
    const std::size_t e = body.find_last_not_of(" \t\r\n");
    return b == std::string::npos ? "" : body.substr(b, e - b + 1);
  }
  return "";
}

std::string attribute(const std::string& attrs, const std::string& name, const char* fallback) {
  const std::size_t at = attrs.find(name + "=\"");
  if (at == std::string::npos) return fallback;
  const std::size_t start = at + name.size() + 2;
  const std::size_t end = attrs.find('"', start);
  return end == std::string::npos ? fallback : attrs.substr(start, end - start);
}

// A credential: "file:PATH" must be a readable, non-empty file; "data:,..." must carry data.
bool credential_usable(const std::string& section, const char* tag, std::string* path, std::string* error) {
  bool found = false;
  const std::string value = last_element(section, tag, &found);
  if (value.empty()) {
    *error = std::string("DDS Security: <") + tag + "> missing in the Cyclone configuration's <Security>";
    return false;
  }
  if (value.rfind("data:", 0) == 0) {
    if (value.size() <= 6) {
      *error = std::string("DDS Security: <") + tag + "> is an empty data: URI";
      return false;
    }
    return true;
  }
  std::string p = value;
  for (const char* prefix : {"file://", "file:"}) {
    if (p.rfind(prefix, 0) == 0) {
      p.erase(0, std::string(prefix).size());
      break;
    }
  }
  if (p.find('$') != std::string::npos) {
    *error = std::string("DDS Security: <") + tag + "> " + value + " uses a variable: write the path out";
    return false;
  }
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  char byte = 0;
  const bool readable = fd >= 0 && ::read(fd, &byte, 1) == 1;
  if (fd >= 0) ::close(fd);
  if (!readable) {
    *error = std::string("DDS Security: ") + tag + " " + p + " is missing, unreadable or empty";
    return false;
  }
  if (path != nullptr) *path = p;
  return true;
}

struct Plugin {
  const char* element;
  const char* path;
  const char* init;
  const char* finalize;
};

constexpr Plugin kPlugins[] = {
    {"Authentication", "dds_security_auth", "init_authentication", "finalize_authentication"},
    {"Cryptographic", "dds_security_crypto", "init_crypto", "finalize_crypto"},
    {"AccessControl", "dds_security_ac", "init_access_control", "finalize_access_control"},
};

// Loads the plugin as Cyclone would (dds_security_plugins.c: ddsrt_dlopen with translation,
// then the two functions) and unloads it again.
bool plugin_loads(const std::string& section, const Plugin& p, std::string* error) {
  bool found = false;
  const std::string body = last_element(section, p.element, &found);
  if (!found) {
    *error = std::string("DDS Security: <") + p.element + "> missing in the Cyclone configuration's <Security>";
    return false;
  }
  std::string attrs;
  bool has_library = false;
  (void)last_element(body, "Library", &has_library, &attrs);
  std::string path = attribute(attrs, "path", p.path);
  if (path.rfind("file://", 0) == 0) path.erase(0, 7);
  const std::string init = attribute(attrs, "initFunction", p.init);
  const std::string fini = attribute(attrs, "finalizeFunction", p.finalize);
  ddsrt_dynlib_t lib = nullptr;
  if (path.empty() || ddsrt_dlopen(path.c_str(), true, &lib) != DDS_RETCODE_OK) {
    char why[256] = "";
    (void)ddsrt_dlerror(why, sizeof why);
    *error = std::string("DDS Security: the ") + p.element + " plugin '" + path + "' cannot be loaded: " + why;
    return false;
  }
  void* f = nullptr;
  void* g = nullptr;
  const bool ok = ddsrt_dlsym(lib, init.c_str(), &f) == DDS_RETCODE_OK && ddsrt_dlsym(lib, fini.c_str(), &g) == DDS_RETCODE_OK;
  (void)ddsrt_dlclose(lib);
  if (!ok) {
    *error = std::string("DDS Security: the ") + p.element + " plugin '" + path + "' has no " + init + "/" + fini;
  }
  return ok;
}

// An OpenSSL time as text ("Dec 21 10:00:00 2026 GMT").
std::string time_text(const ASN1_TIME* t) {
  if (t == nullptr) return "?";
  BIO* b = BIO_new(BIO_s_mem());
  if (b == nullptr) return "?";
  (void)ASN1_TIME_print(b, t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  std::string out = n > 0 ? std::string(data, static_cast<std::size_t>(n)) : "?";
  BIO_free(b);
  return out;
}

template <typename T, typename Read>
T* read_pem(const std::string& path, Read read) {
  BIO* b = BIO_new_file(path.c_str(), "r");
  if (b == nullptr) return nullptr;
  T* x = read(b, nullptr, nullptr, nullptr);
  BIO_free(b);
  return x;
}

// What a failed verification means for the operator, with the dates that decide it.
std::string verify_failure(int code, X509* cert, X509_CRL* crl) {
  std::string why = X509_verify_cert_error_string(code);
  switch (code) {
    case X509_V_ERR_CERT_HAS_EXPIRED:
      return why + " (not after " + time_text(X509_get0_notAfter(cert)) + "): issue a new one (make-credentials)";
    case X509_V_ERR_CERT_NOT_YET_VALID:
      return why + " (not before " + time_text(X509_get0_notBefore(cert)) + "; is the clock right?)";
    case X509_V_ERR_CRL_HAS_EXPIRED:
      return why + " (next update was " + time_text(X509_CRL_get0_nextUpdate(crl)) +
             "): make-credentials DIR --renew-crl";
    case X509_V_ERR_CRL_NOT_YET_VALID:
      return why + " (last update " + time_text(X509_CRL_get0_lastUpdate(crl)) + "; is the clock right?)";
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY:
    case X509_V_ERR_CERT_SIGNATURE_FAILURE:
      return why + ": the certificate was not issued by this IdentityCA (another credential set?)";
    case X509_V_ERR_UNABLE_TO_GET_CRL:
    case X509_V_ERR_CRL_SIGNATURE_FAILURE:
      return why + ": the CRL is not the IdentityCA's";
    default: return why;
  }
}

// The local identity as Cyclone's authentication plugin judges it when the participant is
// created (the chain to the IdentityCA, the validity dates, the CRL, the private key), checked
// here so that a refusal names its reason: Cyclone only reports a failed participant creation.
bool identity_verifies(const std::string& ca_path, const std::string& cert_path, const std::string& key_path,
                       const std::string& crl_path, std::string* error) {
  X509* ca = read_pem<X509>(ca_path, PEM_read_bio_X509);
  X509* cert = read_pem<X509>(cert_path, PEM_read_bio_X509);
  EVP_PKEY* key = read_pem<EVP_PKEY>(key_path, PEM_read_bio_PrivateKey);
  X509_CRL* crl = read_pem<X509_CRL>(crl_path, PEM_read_bio_X509_CRL);
  X509_STORE* store = X509_STORE_new();
  X509_STORE_CTX* ctx = X509_STORE_CTX_new();
  bool ok = false;
  if (ca == nullptr) {
    *error = "DDS Security: IdentityCA " + ca_path + " is not a PEM certificate";
  } else if (cert == nullptr) {
    *error = "DDS Security: IdentityCertificate " + cert_path + " is not a PEM certificate";
  } else if (key == nullptr) {
    *error = "DDS Security: PrivateKey " + key_path + " is not an unencrypted PEM private key";
  } else if (X509_check_private_key(cert, key) != 1) {
    *error = "DDS Security: PrivateKey " + key_path + " does not belong to IdentityCertificate " + cert_path;
  } else if (crl == nullptr) {
    *error = "DDS Security: CRL " + crl_path + " is not a PEM CRL (malformed or truncated)";
  } else if (store == nullptr || ctx == nullptr || X509_STORE_add_cert(store, ca) != 1 ||
             X509_STORE_add_crl(store, crl) != 1 || X509_STORE_CTX_init(ctx, store, cert, nullptr) != 1) {
    *error = "DDS Security: cannot check IdentityCertificate " + cert_path + " (OpenSSL)";
  } else {
    X509_STORE_CTX_set_flags(ctx, X509_V_FLAG_CRL_CHECK);
    ok = X509_verify_cert(ctx) == 1;
    if (!ok) {
      *error = "DDS Security: IdentityCertificate " + cert_path + " refused against IdentityCA " + ca_path + " and CRL " +
               crl_path + ": " + verify_failure(X509_STORE_CTX_get_error(ctx), cert, crl);
    }
  }
  X509_STORE_CTX_free(ctx);
  X509_STORE_free(store);
  X509_CRL_free(crl);
  EVP_PKEY_free(key);
  X509_free(cert);
  X509_free(ca);
  return ok;
}

}  // namespace

bool check_transport_security(const char* cyclonedds_uri, TransportSecurity* out, std::string* error) {
  *out = TransportSecurity{};
  std::string text;
  if (!read_config(cyclonedds_uri, &text, error)) return false;
  text = strip_comments(text);
  bool found = false;
  std::string section = last_element(text, "Security", &found);
  if (!found) section = last_element(text, "DDSSecurity", &found);
  if (!found) {
    *error = std::string("the Cyclone configuration (CYCLONEDDS_URI=") + (cyclonedds_uri ? cyclonedds_uri : "unset") +
             ") has no <Security> section: DDS Security is off";
    return false;
  }
  out->present = true;
  for (const Plugin& p : kPlugins) {
    if (!plugin_loads(section, p, error)) return false;
  }
  std::string ca, cert, key;
  if (!credential_usable(section, "IdentityCA", &ca, error) || !credential_usable(section, "IdentityCertificate", &cert, error) ||
      !credential_usable(section, "PrivateKey", &key, error)) {
    return false;
  }
  for (const char* tag : {"PermissionsCA", "Governance", "Permissions"}) {
    if (!credential_usable(section, tag, nullptr, error)) return false;
  }
  if (!credential_usable(section, "CRL", &out->crl_path, error)) return false;
  // data: URIs (empty paths) are Cyclone's to judge alone.
  if (ca.empty() || cert.empty() || key.empty() || out->crl_path.empty()) return true;
  return identity_verifies(ca, cert, key, out->crl_path, error);
}

}  // namespace fsw::io::dds
