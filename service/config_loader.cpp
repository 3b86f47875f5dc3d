#include "config_loader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <google/protobuf/io/tokenizer.h>

#include "bigha/wire/bigha.h"
#include "bigha/wire/participant.hpp"
#include "memory_budget.hpp"
#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

namespace bigha::service {

namespace {

// Collects the first error as "<source>:<line>:<col>: <message>" (protobuf counts from 0).
class FirstErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  explicit FirstErrorCollector(std::string source) : source_(std::move(source)) {}
  void AddError(int line, google::protobuf::io::ColumnNumber column, const std::string& message) override {
    if (first_.empty()) first_ = source_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
  }
  void AddWarning(int line, google::protobuf::io::ColumnNumber column, const std::string& message) override {
    spdlog::warn("{}:{}:{}: {}", source_, line + 1, column + 1, message);
  }
  const std::string& first() const { return first_; }

 private:
  std::string source_;
  std::string first_;
};

[[noreturn]] void fail(const std::string& source, const std::string& field, const std::string& what) {
  throw ConfigError(source + ": field '" + field + "': " + what);
}

template <class T>
void require_at_most(const std::string& source, const std::string& field, T value, T maximum) {
  if (value > maximum) {
    std::ostringstream out;
    out << "must be at most " << maximum << " (the wire's bound, idl/bigha.idl), got " << value;
    fail(source, field, out.str());
  }
}

template <class T>
void require_at_least(const std::string& source, const std::string& field, T value, T minimum, const std::string& why = "") {
  if (value < minimum) {
    std::ostringstream out;
    out << "must be at least " << minimum << (why.empty() ? "" : " (" + why + ")") << ", got " << value;
    fail(source, field, out.str());
  }
}

void require_positive_finite(const std::string& source, const std::string& field, double value) {
  if (!std::isfinite(value) || value <= 0) {
    std::ostringstream out;
    out << "must be a positive number, got " << value;
    fail(source, field, out.str());
  }
}

}  // namespace

void validate_config(const DaemonConfig& c, const std::string& source) {
  if (c.name().empty()) fail(source, "name", "must not be empty: it tells daemons of one domain apart");
  if (c.pool().empty()) fail(source, "pool", "must not be empty (use \"default\")");
  require_at_least<uint32_t>(source, "slots", c.slots(), 1);
  if (c.slots() > 64) fail(source, "slots", "must be at most 64, got " + std::to_string(c.slots()));
  if (c.queue_bound() > 100000) fail(source, "queue_bound", "must be at most 100000, got " + std::to_string(c.queue_bound()));
  if (!c.has_limits()) fail(source, "limits", "is required");
  const Limits& l = c.limits();
  require_at_least<uint64_t>(source, "limits.max_map_cells", l.max_map_cells(), 1000000, "a 1000 x 1000 map");
  require_at_most<uint64_t>(source, "limits.max_map_cells", l.max_map_cells(), BIGHA_MAX_MAP_CELLS);
  require_at_least<uint32_t>(source, "limits.max_maps", l.max_maps(), 1);
  require_at_most<uint32_t>(source, "limits.max_maps", l.max_maps(), BIGHA_MAX_MAPS_LISTED);
  require_at_least<uint32_t>(source, "limits.max_path_states", l.max_path_states(), 2);
  require_at_most<uint32_t>(source, "limits.max_path_states", l.max_path_states(), BIGHA_MAX_PATH_STATES);
  require_at_least<uint64_t>(source, "limits.max_expansions", l.max_expansions(), 1);
  require_positive_finite(source, "limits.max_deadline_ms", l.max_deadline_ms());
  require_at_least<uint32_t>(source, "limits.max_id_length", l.max_id_length(), 8);
  if (l.max_requests_per_s_per_client() != 0) {
    require_positive_finite(source, "limits.max_requests_per_s_per_client", l.max_requests_per_s_per_client());
    if (l.max_requests_per_s_per_client() > 1e6) {
      fail(source, "limits.max_requests_per_s_per_client", "must be at most 1e6 requests/s");
    }
  }
  require_at_most<uint32_t>(source, "limits.max_debug_tree_vertices", l.max_debug_tree_vertices(), BIGHA_MAX_TREE_EDGES);
  const Defaults& d = c.defaults();
  if (c.has_defaults()) {
    spdlog::warn("{}: defaults is obsolete and ignored: a request's budget of 0 means up to limits.max_expansions "
                 "and limits.max_deadline_ms (remove it)", source);
  }
  if (d.max_expansions_per_direction() > l.max_expansions()) {
    fail(source, "defaults.max_expansions_per_direction", "must not exceed limits.max_expansions (" +
         std::to_string(l.max_expansions()) + "), got " + std::to_string(d.max_expansions_per_direction()));
  }
  if (!std::isfinite(d.deadline_ms()) || d.deadline_ms() < 0 || d.deadline_ms() > l.max_deadline_ms()) {
    fail(source, "defaults.deadline_ms", "must be in 0..limits.max_deadline_ms (" + std::to_string(l.max_deadline_ms()) +
         "), got " + std::to_string(d.deadline_ms()));
  }
  if (static_cast<uint64_t>(c.builtin_maps_size()) > l.max_maps()) {  // as int, max_maps >= 2^31 went negative
    fail(source, "builtin_maps", "holds " + std::to_string(c.builtin_maps_size()) + " maps, more than limits.max_maps");
  }
  std::set<std::string> ids;
  for (int i = 0; i < c.builtin_maps_size(); ++i) {
    const BuiltinMap& m = c.builtin_maps(i);
    const std::string field = "builtin_maps[" + std::to_string(i) + "]";
    if (m.id().empty()) fail(source, field + ".id", "must not be empty");
    if (!ids.insert(m.id()).second) fail(source, field + ".id", "'" + m.id() + "' appears twice");
    switch (m.source_case()) {
      case BuiltinMap::kPath:
        if (m.path().empty()) fail(source, field + ".path", "must not be empty");
        break;
      case BuiltinMap::kGenerated:
        if (m.generated() != "city" && m.generated() != "terrain") {
          fail(source, field + ".generated", "must be \"city\" or \"terrain\", got \"" + m.generated() + "\"");
        }
        break;
      case BuiltinMap::SOURCE_NOT_SET:
        fail(source, field, "needs a path or generated");
    }
    if (m.resolution_m() != 0) require_positive_finite(source, field + ".resolution_m", m.resolution_m());
    if (static_cast<uint64_t>(m.width()) * m.height() > l.max_map_cells()) {
      fail(source, field + ".width", "width * height exceeds limits.max_map_cells");
    }
  }
  if (static_cast<uint64_t>(c.vehicles_size()) > BIGHA_MAX_VEHICLES_LISTED) {
    fail(source, "vehicles", "holds " + std::to_string(c.vehicles_size()) + " profiles, more than the " +
                                 std::to_string(BIGHA_MAX_VEHICLES_LISTED) + " a daemon status lists (idl/bigha.idl)");
  }
  for (int i = 0; i < c.vehicles_size(); ++i) {  // the profiles themselves are loaded at start (vehicle_profiles.hpp)
    const VehicleProfileSource& v = c.vehicles(i);
    std::string field = "vehicles[";
    field += std::to_string(i);
    field += "]";
    if (v.source_case() == VehicleProfileSource::SOURCE_NOT_SET) fail(source, field, "needs a path or builtin");
    if (v.source_case() == VehicleProfileSource::kPath && v.path().empty()) fail(source, field + ".path", "must not be empty");
  }
  require_positive_finite(source, "status_period_s", c.status_period_s());
  if (c.participant_lease_s() != 0) {
    try {
      wire::check_lease_s(c.participant_lease_s(), "the participant lease");
    } catch (const std::invalid_argument& e) {
      fail(source, "participant_lease_s", e.what());
    }
  }
  if (!std::isfinite(l.reply_match_timeout_s()) || l.reply_match_timeout_s() < 0 || l.reply_match_timeout_s() > 60) {
    fail(source, "limits.reply_match_timeout_s", "must be in 0..60 seconds (0 = 2), got " + std::to_string(l.reply_match_timeout_s()));
  }
  for (int i = 0; i < c.map_owners_size(); ++i) {
    const std::string field = "map_owners[" + std::to_string(i) + "]";
    if (c.map_owners(i).map_id().empty() || c.map_owners(i).owner().empty()) fail(source, field, "needs a map_id and an owner");
    for (const BuiltinMap& m : c.builtin_maps()) {
      if (m.id() == c.map_owners(i).map_id()) fail(source, field + ".map_id", "'" + m.id() + "' is a built-in map (read-only)");
    }
  }
  // The memory budget must hold its reserves, one largest map and the slots' plans.
  DaemonConfig with_defaults = c;
  apply_default_limits(with_defaults);
  try {
    (void)plan_memory(with_defaults, /*secure=*/false);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source + ": " + e.what());
  }
  static const std::set<std::string> kLevels = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  if (!c.log_level().empty() && !kLevels.count(c.log_level())) {
    fail(source, "log_level", "must be one of trace, debug, info, warn, error, critical, off; got \"" + c.log_level() + "\"");
  }
}

void apply_default_limits(DaemonConfig& config) {
  Limits& l = *config.mutable_limits();
  if (l.max_requests_per_s_per_client() == 0) l.set_max_requests_per_s_per_client(kDefaultRequestsPerSPerClient);
  if (l.max_request_burst_per_client() == 0) l.set_max_request_burst_per_client(kDefaultRequestBurstPerClient);
  if (l.max_queued_per_client() == 0) l.set_max_queued_per_client(kDefaultQueuedPerClient);
  if (l.max_running_per_client() == 0) l.set_max_running_per_client(std::max<uint32_t>(config.slots(), 2) - 1);
  if (l.max_memory_mb() == 0) l.set_max_memory_mb(kDefaultMaxMemoryMb);
  if (l.max_maps_per_owner() == 0) l.set_max_maps_per_owner(std::max<uint32_t>(l.max_maps() / 4, 1));
  if (l.reply_match_timeout_s() == 0) l.set_reply_match_timeout_s(kDefaultReplyMatchTimeoutS);
  if (l.max_watches() == 0) l.set_max_watches(kDefaultMaxWatches);
  if (l.max_watches_per_client() == 0) l.set_max_watches_per_client(kDefaultMaxWatchesPerClient);
  if (config.participant_lease_s() == 0) config.set_participant_lease_s(kDefaultDaemonLeaseS);
}

DaemonConfig parse_config(std::string_view text, const std::string& source) {
  DaemonConfig config;
  google::protobuf::TextFormat::Parser parser;
  FirstErrorCollector errors(source);
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(std::string(text), &config)) {
    throw ConfigError(errors.first().empty() ? source + ": cannot parse the configuration" : errors.first());
  }
  validate_config(config, source);
  apply_default_limits(config);
  return config;
}

DaemonConfig load_config_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the configuration file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), path);
}

}  // namespace bigha::service
