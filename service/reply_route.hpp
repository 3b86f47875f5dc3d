#pragma once
// Who sent a request and where its answers go, as the transport told the daemon (never a field of
// the request): its identity keys the request, its participant is where answers are addressed.
#include <string>

#include "bigha/wire/identity.hpp"

namespace bigha::service {

struct ReplyRoute {
  std::string request_id;
  // Plain mode: the sending participant ("guid:..."); secure mode: its certificate subject
  // ("subject:..."). Requests (their ids, cancels, replaces) and map ownership are keyed by it.
  std::string identity;
  // Whose limits the request counts against: plain mode the sending process (wire::process_account,
  // "process:..."), secure mode the subject (= identity). Rate limits, queue and slot shares and
  // the scheduler's round robin count accounts, so more participants buy a process nothing.
  std::string account;
  // The request's writer declared wire::kReadersFirstUserData: the requester's readers matched the
  // daemon's writers before it sent, so its answers need no settle (reply_outbox.hpp).
  bool readers_first = false;
  std::string requester;          // the sending participant ("guid:..."), written into every answer
  wire::GuidPrefix participant;   // the same, as DDS names it: answers wait until its readers matched
};

}  // namespace bigha::service
