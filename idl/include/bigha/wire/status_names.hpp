#pragma once
// The names of the wire's enums as logs and reports print them ("ACCEPTED", ...).
#include "bigha/wire/bigha.h"

namespace bigha::wire {

// "ACCEPTED", "EXECUTING", "SUCCEEDED", "CANCELED", "ABORTED", "REJECTED"; "?" for a value the IDL
// does not name.
const char* status_kind_name(StatusKind s);

}  // namespace bigha::wire
