#include <algorithm>

#include <fastdds/dds/publisher/DataWriter.hpp>

#include "bigha/wire/endpoints.hpp"
#include "client_impl.hpp"
#include "wire_messages.hpp"

// The map publisher: full maps and patches with their epochs and versions, the full map re-sent to
// late-joining daemons after patches, and what the daemons report of the maps.
namespace bigha {

namespace dds = eprosima::fastdds::dds;
using Info = dds::SampleInfo;
using namespace client_detail;

void Client::Impl::schedule_republish() {
  {
    std::lock_guard lock(republish_mutex);
    republish_pending = true;
  }
  republish_cv.notify_all();
}

// A late-joining daemon gets the last sample of each map id from the writer's history; if that is
// a patch it cannot apply it, so the full map is re-sent at its current version (daemons that hold
// that version ignore it, one that holds none takes it).
void Client::Impl::republish_loop() {
  std::unique_lock lock(republish_mutex);
  while (true) {
    republish_cv.wait(lock, [&] { return stopping || republish_pending; });
    if (stopping) return;
    republish_pending = false;
    lock.unlock();
    {
      std::lock_guard maps_lock(maps_mutex);
      for (auto& [id, m] : local_maps) {
        if (!m.last_was_patch) continue;
        wire::MapUpdate u = to_wire_full_map(id, m.epoch, m.version, m.grid);
        wire::write_sample(map_writer, &u);
        m.last_was_patch = false;
      }
    }
    lock.lock();
  }
}

Client::Impl::Reported Client::Impl::reported(const std::string& map_id) const {
  Reported r;
  for (const auto& d : daemons->live()) {
    for (const auto& m : d.info.maps) {
      if (m.id != map_id) continue;
      if (!r.held || m.epoch > r.epoch || (m.epoch == r.epoch && m.version > r.version)) r = {true, m.epoch, m.version, m.owner};
    }
  }
  return r;
}

void Client::Impl::wait_acknowledged(const std::string& what) {
  const eprosima::fastrtps::Duration_t timeout(std::max(1.0, options.discovery_timeout_s));
  if (map_writer->wait_for_acknowledgments(timeout) != ReturnCode_t::RETCODE_OK) {
    throw ClientError(what + " was not acknowledged by the daemons within " + std::to_string(options.discovery_timeout_s) + " s");
  }
}

void Client::start_new_map_epoch(const std::string& map_id) {
  std::lock_guard lock(impl_->maps_mutex);
  impl_->local_maps[map_id].new_epoch = true;
}

uint64_t Client::publish_map(const std::string& map_id, const GridMap& map, uint64_t version, bool wait_for_ack) {
  try {
    map.validate();
  } catch (const std::invalid_argument& e) {
    throw ClientError("map '" + map_id + "': " + e.what());
  }
  if (map_id.empty() || map_id.size() > BIGHA_MAX_ID_LENGTH) {
    throw ClientError("map id '" + map_id + "' must have 1 to " + std::to_string(BIGHA_MAX_ID_LENGTH) + " characters");
  }
  if (static_cast<uint64_t>(map.width) * static_cast<uint64_t>(map.height) > BIGHA_MAX_MAP_CELLS) {
    throw ClientError("map '" + map_id + "': " + std::to_string(map.width) + " x " + std::to_string(map.height) +
                      " cells is more than a map update carries (" + std::to_string(BIGHA_MAX_MAP_CELLS) + ")");
  }
  dds::DataWriter* map_writer = impl_->ensure_map_writer();
  if (wait_for_ack) {
    auto live = impl_->wait_daemons(impl_->options.discovery_timeout_s, impl_->options.daemon, false);
    if (live.empty()) throw ClientError(impl_->no_daemon_message(impl_->options.daemon));
    std::vector<wire::GuidPrefix> participants;
    const uint64_t cells = static_cast<uint64_t>(map.width) * static_cast<uint64_t>(map.height);
    for (const auto& d : live) {
      participants.push_back(d.participant);
      if (d.info.max_map_cells != 0 && cells > d.info.max_map_cells) {
        throw ClientError("map '" + map_id + "': " + std::to_string(map.width) + " x " + std::to_string(map.height) + " = " +
                          std::to_string(cells) + " cells, more than daemon '" + d.info.name + "' takes (its limits.max_map_cells = " +
                          std::to_string(d.info.max_map_cells) + ")");
      }
    }
    impl_->wait_for_writer_match(impl_->map_listener->peers, participants);
  }
  const Impl::Reported held = impl_->reported(map_id);
  if (held.held && !held.owner.empty() && held.owner != impl_->identity) {
    throw ClientError("map '" + map_id + "' belongs to " + held.owner + (held.owner == "builtin" ? " (a built-in map, read-only)" : "") +
                      "; publish it under another id");
  }
  wire::MapUpdate sample;
  {
    std::lock_guard lock(impl_->maps_mutex);
    auto [it, fresh] = impl_->local_maps.try_emplace(map_id);
    Impl::LocalMap& local = it->second;
    if (fresh && held.held && held.owner == impl_->identity) {
      // A map this identity published before (secure mode: another process with its certificate).
      local.epoch = held.epoch;
      local.version = held.version;
    } else if (fresh || local.new_epoch) {
      // A new epoch numbers afresh; daemons holding an older epoch of it take it as such.
      local.epoch = std::max(held.held ? held.epoch + 1 : 1u, local.new_epoch ? local.epoch + 1 : 1u);
      local.version = 0;
    }
    local.new_epoch = false;
    if (version == 0) version = local.version + 1;
    if (local.version > 0 && version <= local.version) {
      throw ClientError("map '" + map_id + "': version " + std::to_string(version) + " is not after version " +
                        std::to_string(local.version) + " of epoch " + std::to_string(local.epoch) +
                        ": versions only advance (start_new_map_epoch() renumbers)");
    }
    sample = to_wire_full_map(map_id, local.epoch, version, map);
    if (!wire::write_sample(map_writer, &sample)) throw ClientError("map '" + map_id + "' could not be written to DDS");
    local.grid = map;
    local.version = version;
    local.last_was_patch = false;
  }
  if (wait_for_ack) impl_->wait_acknowledged("map '" + map_id + "' version " + std::to_string(version));
  return version;
}

uint64_t Client::publish_patch(const std::string& map_id, int col, int row, const GridMap& patch, bool wait_for_ack) {
  dds::DataWriter* map_writer = impl_->ensure_map_writer();
  uint64_t version = 0;
  {
    std::lock_guard lock(impl_->maps_mutex);
    auto it = impl_->local_maps.find(map_id);
    if (it == impl_->local_maps.end() || it->second.version == 0) {
      throw ClientError("map '" + map_id + "': publish the full map with publish_map() before patches");
    }
    GridMap& grid = it->second.grid;
    if (col < 0 || row < 0 || col + patch.width > grid.width || row + patch.height > grid.height ||
        patch.traversability.size() != static_cast<std::size_t>(patch.width) * patch.height) {
      throw ClientError("map '" + map_id + "': the patch leaves the map or its layer size is wrong");
    }
    if (!patch.elevation_m.empty() && (!grid.has_elevation() || patch.elevation_m.size() != patch.traversability.size())) {
      throw ClientError("map '" + map_id + "': the patch carries elevation the map does not have, or of the wrong size");
    }
    if (patch.has_unknown() && patch.unknown.size() != patch.traversability.size()) {
      throw ClientError("map '" + map_id + "': the patch's unknown-cell layer has the wrong size");
    }
    const uint64_t base = it->second.version;
    version = base + 1;
    wire::MapUpdate sample = to_wire_patch(map_id, it->second.epoch, version, base, col, row, patch);
    if (!wire::write_sample(map_writer, &sample)) throw ClientError("map '" + map_id + "' patch could not be written to DDS");
    write_patch(grid, col, row, patch);
    it->second.version = version;
    it->second.last_was_patch = true;
  }
  if (wait_for_ack) impl_->wait_acknowledged("map '" + map_id + "' patch version " + std::to_string(version));
  return version;
}

bool Client::wait_for_map_version(const std::string& map_id, uint64_t version, double timeout_s,
                                  std::string* rejection) const {
  std::optional<uint32_t> epoch;
  {
    std::lock_guard lock(impl_->maps_mutex);
    auto it = impl_->local_maps.find(map_id);
    if (it != impl_->local_maps.end() && it->second.version > 0) epoch = it->second.epoch;
  }
  const auto until = Clock::now() + seconds(timeout_s);
  while (true) {
    for (const auto& d : impl_->daemons->live()) {
      for (const auto& m : d.info.maps) {
        // Versions of an epoch advance one by one: a later one means this one was applied.
        if (m.id == map_id && (!epoch || (m.owner == impl_->identity && m.epoch == *epoch)) && m.version >= version) return true;
      }
      for (const auto& r : d.info.map_rejections) {
        if (r.map_id == map_id && r.version == version && (!epoch || (r.publisher == impl_->identity && r.epoch == *epoch))) {
          if (rejection != nullptr) *rejection = "daemon '" + d.info.name + "': " + r.reason;
          return false;
        }
      }
    }
    if (Clock::now() >= until) return false;
    impl_->daemons->wait_until(std::min(until, Clock::now() + std::chrono::milliseconds(50)));
  }
}

}  // namespace bigha
