#pragma once
// The files of a secure-mode (DDS Security) folder, checked before Fast DDS reads them: Fast DDS 2.9
// refuses a bad identity with an empty log message, so the common mistakes (a missing file, a
// certificate the identity CA did not sign or that expired, a key of another certificate, governance
// or permissions not signed by the permissions CA) are found here, with the same OpenSSL checks and
// flags as its PKI-DH and Access-Permissions plugins, and reported in one sentence.
#include <filesystem>
#include <string>

namespace bigha::wire::detail {

// The absolute folder when its six files (kSecurityFiles) are readable and consistent; otherwise
// throws std::runtime_error naming the option, the file and what is wrong with it.
std::filesystem::path checked_security_dir(const std::string& security_dir);

// After Fast DDS refused a folder that checked_security_dir() accepted (it gives no reason for some
// refusals): the likely cause, e.g. that the permissions hold no grant for the certificate's subject.
std::string likely_refusal_cause(const std::filesystem::path& dir);

}  // namespace bigha::wire::detail
