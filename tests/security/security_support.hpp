#pragma once
// What every tests/security test shares: a daemon configuration, fresh daemon statuses as a
// bystander sees them, and the checks that the victim's request ended exactly once as it should.
#include <string>

#include "bigha/client/client.hpp"
#include "daemon_process.hpp"
#include "hostile_peer.hpp"

namespace bigha::security_test {

// A daemon named `name` with the generated city map; `limits` is added inside limits { }.
std::string daemon_config(const std::string& name, int slots = 2, int queue_bound = 8, const std::string& limits = "",
                          const std::string& extra = "");

// The daemon's status as `observer` sees it, written after this call (so it counts what came before).
DaemonInfo fresh_status(const Client& observer, const std::string& name, double timeout_s = 10);

// Whether the daemon lists a refusal (of a sample, a claim or a request) whose text has `needle`,
// and, when `peer` is given, that names that peer.
bool lists_refusal(const DaemonInfo& d, const std::string& needle, const std::string& peer = "");
bool lists_map_rejection(const DaemonInfo& d, const std::string& map_id, const std::string& needle,
                         const std::string& publisher = "");

// The victim's request: succeeded with solutions, and exactly one terminal status.
void expect_served_once(const PlanOutcome& outcome);

// A quick city request (a few thousand expansions).
PlanRequest quick_request();

// A reliable volatile writer delivers only to the readers it has matched, and the spy's reader having
// matched the victim's writer says nothing of the converse: this plans quick requests (each waited
// for) until the spy has read one, so that the victim's next request reaches it. Throws after 20 tries.
void reach_spy(Client& victim, const RequestSpy& spy);

}  // namespace bigha::security_test
