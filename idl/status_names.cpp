#include "bigha/wire/status_names.hpp"

namespace bigha::wire {

const char* status_kind_name(StatusKind s) {
  switch (s) {
    case ACCEPTED: return "ACCEPTED";
    case EXECUTING: return "EXECUTING";
    case SUCCEEDED: return "SUCCEEDED";
    case CANCELED: return "CANCELED";
    case ABORTED: return "ABORTED";
    case REJECTED: return "REJECTED";
  }
  return "?";
}

}  // namespace bigha::wire
