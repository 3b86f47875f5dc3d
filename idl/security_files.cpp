#include "security_files.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <system_error>

#include "bigha/wire/participant.hpp"

namespace bigha::wire {

namespace fs = std::filesystem;

namespace {

template <class T, void (*Free)(T*)>
struct Freer {
  void operator()(T* p) const { Free(p); }
};
using BioPtr = std::unique_ptr<BIO, Freer<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Freer<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Freer<EVP_PKEY, EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Freer<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Freer<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Freer<PKCS7, PKCS7_free>>;

// The folder's problems all read "secure mode (--security DIR / security_dir 'DIR'): ...".
struct Folder {
  std::string given;
  fs::path dir;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("secure mode (--security DIR / security_dir '" + given + "'): " + what);
  }
  std::string path(const char* file) const { return (dir / file).string(); }
  // The reason OpenSSL gave last, or `fallback`.
  static std::string openssl_reason(const char* fallback) {
    const unsigned long code = ERR_peek_last_error();
    const char* reason = code != 0 ? ERR_reason_error_string(code) : nullptr;
    ERR_clear_error();
    return reason != nullptr ? reason : fallback;
  }
  BioPtr open(const char* file) const {
    BioPtr in(BIO_new_file(path(file).c_str(), "r"));
    if (!in) fail("cannot read " + path(file));
    return in;
  }
  X509Ptr certificate(const char* file) const {
    X509Ptr cert(PEM_read_bio_X509(open(file).get(), nullptr, nullptr, nullptr));
    if (!cert) fail(path(file) + " is not a PEM certificate (" + openssl_reason("unreadable") + ")");
    return cert;
  }
  KeyPtr private_key(const char* file) const {
    KeyPtr key(PEM_read_bio_PrivateKey(open(file).get(), nullptr, nullptr, nullptr));
    if (!key) fail(path(file) + " is not an unencrypted PEM private key (" + openssl_reason("unreadable") + ")");
    return key;
  }
};

std::string subject_of(X509* cert) {
  BioPtr out(BIO_new(BIO_s_mem()));
  if (!out || X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253) < 0) return "?";
  char* text = nullptr;
  const long length = BIO_get_mem_data(out.get(), &text);
  return std::string(text, static_cast<std::size_t>(length));
}

StorePtr store_of(const Folder& f, X509* ca, const char* file) {
  StorePtr store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) f.fail("cannot use " + f.path(file) + " as a trust anchor");
  return store;
}

// As Fast DDS's PKI-DH plugin validates the local identity (X509 strict mode).
void check_identity(const Folder& f) {
  X509Ptr ca = f.certificate("identity_ca.pem");
  X509Ptr cert = f.certificate("cert.pem");
  KeyPtr key = f.private_key("key.pem");
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    f.fail(f.path("key.pem") + " is not the private key of " + f.path("cert.pem"));
  }
  StorePtr store = store_of(f, ca.get(), "identity_ca.pem");
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) != 1) f.fail("cannot verify certificates");
  X509_STORE_CTX_set_flags(ctx.get(), X509_V_FLAG_X509_STRICT | X509_V_FLAG_CHECK_SS_SIGNATURE | X509_V_FLAG_POLICY_CHECK);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int error = X509_STORE_CTX_get_error(ctx.get());
    ERR_clear_error();
    f.fail("the certificate " + f.path("cert.pem") + " ('" + subject_of(cert.get()) + "') is not valid under the identity CA " +
           f.path("identity_ca.pem") + " ('" + subject_of(ca.get()) + "'): " + X509_verify_cert_error_string(error));
  }
}

// As Fast DDS's Access-Permissions plugin reads the governance and the permissions (S/MIME, text).
// Returns the signed text.
std::string check_signed(const Folder& f, X509_STORE* permissions_ca, const char* file) {
  BIO* content = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(f.open(file).get(), &content));
  BioPtr content_owner(content);
  if (!p7) f.fail(f.path(file) + " is not an S/MIME signed document (" + Folder::openssl_reason("unreadable") + ")");
  BioPtr out(BIO_new(BIO_s_mem()));
  if (!out || PKCS7_verify(p7.get(), nullptr, permissions_ca, content, out.get(), PKCS7_TEXT) != 1) {
    f.fail("the signature of " + f.path(file) + " does not verify under the permissions CA " + f.path("permissions_ca.pem") +
           " (" + Folder::openssl_reason("signature failure") + ")");
  }
  char* text = nullptr;
  const long length = BIO_get_mem_data(out.get(), &text);
  return std::string(text, static_cast<std::size_t>(length));
}

// A distinguished name without the blanks around its separators ("CN=a, O=b" -> "CN=a,O=b").
std::string compact_name(const std::string& name) {
  std::string out;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == ' ' && (out.empty() || out.back() == ',' || out.back() == '=' || i + 1 == name.size() ||
                     name[i + 1] == ',' || name[i + 1] == '=' || name[i + 1] == ' ')) {
      continue;
    }
    out += c;
  }
  return out;
}

}  // namespace

namespace detail {

fs::path checked_security_dir(const std::string& security_dir) {
  if (security_dir.empty()) {
    throw std::runtime_error("secure mode (--security DIR / security_dir): the folder is empty; name the folder that holds "
                             "identity_ca.pem, permissions_ca.pem, governance.p7s, permissions.p7s, cert.pem and key.pem");
  }
  Folder f{security_dir, fs::absolute(security_dir).lexically_normal()};
  if (!f.dir.has_filename()) f.dir = f.dir.parent_path();
  for (const char* file : kSecurityFiles) {
    std::error_code ec;
    const bool exists = fs::is_regular_file(f.dir / file, ec);
    if (!exists || !std::ifstream(f.dir / file)) {
      f.fail(f.path(file) + (exists ? " is not readable" : " is missing") +
             "; the folder must hold identity_ca.pem, permissions_ca.pem, governance.p7s, permissions.p7s, cert.pem "
             "and key.pem (scripts/make_security_ca.sh makes a test set)");
    }
  }
  // As ssh does with its keys: a private key others may read is no longer private.
  const fs::perms mode = fs::status(f.dir / "key.pem").permissions();
  if ((mode & (fs::perms::group_all | fs::perms::others_all)) != fs::perms::none) {
    char octal[8];
    std::snprintf(octal, sizeof(octal), "%03o", static_cast<unsigned>(mode) & 0777u);
    f.fail(f.path("key.pem") + " may be read or written by other users (mode " + octal +
           "); a private key must be its owner's only: chmod 600 " + f.path("key.pem"));
  }
  check_identity(f);
  X509Ptr permissions_ca = f.certificate("permissions_ca.pem");
  StorePtr store = store_of(f, permissions_ca.get(), "permissions_ca.pem");
  check_signed(f, store.get(), "governance.p7s");
  check_signed(f, store.get(), "permissions.p7s");
  return f.dir;
}

std::string likely_refusal_cause(const fs::path& dir) {
  try {
    const Folder f{dir.string(), dir};
    const std::string subject = subject_of(f.certificate("cert.pem").get());
    X509Ptr permissions_ca = f.certificate("permissions_ca.pem");
    StorePtr store = store_of(f, permissions_ca.get(), "permissions_ca.pem");
    const std::string permissions = check_signed(f, store.get(), "permissions.p7s");
    // Fast DDS compares names attribute by attribute; blanks around separators are the usual difference.
    const std::string open_tag = "<subject_name>", close_tag = "</subject_name>";
    for (std::size_t at = permissions.find(open_tag); at != std::string::npos; at = permissions.find(open_tag, at + 1)) {
      const std::size_t begin = at + open_tag.size(), end = permissions.find(close_tag, begin);
      if (end == std::string::npos) break;
      if (compact_name(permissions.substr(begin, end - begin)) == compact_name(subject)) {
        return "the permissions have a grant for '" + subject +
               "': check its validity dates and domains, and that the governance covers this domain";
      }
    }
    return "the permissions (" + f.path("permissions.p7s") + ") hold no grant for the certificate's subject '" + subject + "'";
  } catch (const std::exception& e) {
    return e.what();
  }
}

}  // namespace detail

std::string security_subject(const std::string& security_dir) {
  const Folder f{security_dir, fs::absolute(security_dir)};
  return subject_of(f.certificate("cert.pem").get());
}

}  // namespace bigha::wire
