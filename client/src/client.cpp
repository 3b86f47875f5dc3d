#include "bigha/client/client.hpp"

#include "client_impl.hpp"

// The Client's small accessors; the rest lives in client_endpoints.cpp, client_discovery.cpp,
// client_requests.cpp and client_maps.cpp (client_impl.hpp says which does what).
namespace bigha {

Client::Client(ClientOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
Client::~Client() = default;

const std::string& Client::client_id() const { return impl_->options.client_id; }
int Client::domain_id() const { return impl_->domain_id; }
const std::string& Client::identity() const { return impl_->identity; }
const std::string& Client::security_subject() const { return impl_->security_subject; }
uint64_t Client::ignored_answers() const { return impl_->ignored.load(); }
uint64_t Client::contested_daemon_names() const { return impl_->daemons->contested(); }


}  // namespace bigha
