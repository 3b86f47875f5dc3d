#pragma once
// Loads and validates the daemon's configuration (protobuf text format, schema config.proto).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "config.pb.h"

namespace bigha::service {

// A configuration the daemon refuses. The message starts with "<source>:<line>:<col>: " for syntax
// errors and "<source>: field '<path>': " for bad values, e.g.
//   "bighad.pbtxt:4:1: Message type "bigha.service.DaemonConfig" has no field named "slotz"."
//   "bighad.pbtxt: field 'limits.max_map_cells': must be at least 1000000 (a 1000 x 1000 map), got 10"
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The configuration embedded at build time (the text of configs/bighad.pbtxt).
std::string_view default_config_text();

// Parses and validates `text`; `source` names it in messages (a path or "<embedded>").
DaemonConfig parse_config(std::string_view text, const std::string& source);
// Reads FILE and parses it. Relative builtin map paths are later resolved from its folder.
DaemonConfig load_config_file(const std::string& path);

// Checks every value; throws ConfigError naming the first bad field.
void validate_config(const DaemonConfig& config, const std::string& source);

// The per-client limits a configuration leaves at 0 (config.proto, Limits). A vehicle replans at up
// to 25 Hz and cancels now and then: 50 requests/s with a burst of 25 leaves it twice that headroom.
inline constexpr double kDefaultRequestsPerSPerClient = 50.0;
inline constexpr uint32_t kDefaultRequestBurstPerClient = 25;
inline constexpr uint32_t kDefaultQueuedPerClient = 4;
inline constexpr double kDefaultReplyMatchTimeoutS = 2.0;
inline constexpr double kDefaultDaemonLeaseS = 10.0;
inline constexpr uint32_t kDefaultMaxWatches = 256;
inline constexpr uint32_t kDefaultMaxWatchesPerClient = 16;
// Sets those fields (parse_config calls it after validate_config).
void apply_default_limits(DaemonConfig& config);

}  // namespace bigha::service
