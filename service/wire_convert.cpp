#include "wire_convert.hpp"

#include <algorithm>
#include <vector>

#include "bigha/core/models/model.hpp"

namespace bigha::service {

std::string bounded_text(const std::string& text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  std::size_t end = max_bytes >= 3 ? max_bytes - 3 : 0;
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;  // a continuation byte
  return text.substr(0, end) + (max_bytes >= 3 ? "..." : "");
}

MapUpdateData to_map_update(wire::MapUpdate&& s, const std::string& publisher) {
  MapUpdateData u;
  u.map_id = s.map_id();
  u.publisher = publisher;
  u.epoch = s.epoch();
  u.version = s.version();
  u.is_patch = s.kind() == wire::MAP_PATCH;
  u.base_version = s.base_version();
  u.grid.width = static_cast<int>(std::min<uint32_t>(s.width(), 1u << 30));
  u.grid.height = static_cast<int>(std::min<uint32_t>(s.height(), 1u << 30));
  u.grid.resolution_m = s.resolution_m();
  u.grid.origin_x_m = s.origin_x_m();
  u.grid.origin_y_m = s.origin_y_m();
  u.grid.traversability = std::move(s.traversability());
  u.grid.elevation_m = std::move(s.elevation_m());
  u.grid.unknown = std::move(s.unknown());
  u.grid.allow_unknown = s.allow_unknown();
  u.patch_col = static_cast<int>(std::min<uint32_t>(s.patch_col(), 1u << 30));
  u.patch_row = static_cast<int>(std::min<uint32_t>(s.patch_row(), 1u << 30));
  return u;
}

wire::PlanSolution to_wire_solution(const std::string& daemon, const ReplyRoute& route, uint32_t sequence,
                                    uint64_t map_version, const PlanSolutionEvent& e, uint32_t max_path_states) {
  wire::PlanSolution s;
  s.request_id(route.request_id);
  s.requester(route.requester);
  s.daemon(daemon);
  s.sequence_number(sequence);
  s.cost(e.cost);
  const std::size_t n = e.path.size();
  const std::size_t keep = std::min<std::size_t>({n, std::max<uint32_t>(max_path_states, 2), BIGHA_MAX_PATH_STATES});
  s.path().reserve(keep);
  for (std::size_t k = 0; k < keep; ++k) {
    const std::size_t i = keep <= 1 ? 0 : (k * (n - 1)) / (keep - 1);
    wire::PathState state;
    state.state(e.path[i]);
    state.time_s(i < e.times_s.size() ? e.times_s[i] : 0.0);
    s.path().push_back(std::move(state));
  }
  switch (e.source) {
    case SolutionSource::kForwardGoal: s.source(wire::SOURCE_FORWARD); break;
    case SolutionSource::kBackwardGoal: s.source(wire::SOURCE_BACKWARD); break;
    case SolutionSource::kNearMeet: s.source(wire::SOURCE_NEAR_MEET); break;
    case SolutionSource::kPrevious: s.source(wire::SOURCE_PREVIOUS); break;
  }
  s.level_forward(e.level_forward);
  s.level_backward(e.level_backward);
  s.expansions_forward(e.expansions_forward);
  s.expansions_backward(e.expansions_backward);
  s.elapsed_ms(e.elapsed_ms);
  s.map_version(map_version);
  s.path_states_planned(static_cast<uint32_t>(std::min<std::size_t>(n, UINT32_MAX)));
  s.executable(e.executable);
  s.reaches_goal(true);
  if (keep == n) {  // a thinned path's states no longer match the pieces' indices
    s.pieces().reserve(e.pieces.size());
    for (const PathPiece& p : e.pieces) {
      wire::PathPiece w;
      w.kind(static_cast<wire::PathPieceKind>(p.kind));
      w.control(p.control);
      w.first_state(p.first);
      w.last_state(p.last);
      w.cost(p.cost);
      s.pieces().push_back(w);
    }
  }
  return s;
}

wire::PlanSolution to_wire_partial(const std::string& daemon, const ReplyRoute& route, uint32_t sequence,
                                   uint64_t map_version, const PlanPartialPath& p, uint32_t max_path_states) {
  PlanSolutionEvent e;  // the same path fields, sent the same way (thinned alike)
  e.sequence = sequence;
  e.cost = p.cost;
  e.path = p.path;
  e.times_s = p.times_s;
  e.pieces = p.pieces;
  e.executable = p.executable;
  e.depth = p.depth;
  e.expansions_forward = p.expansions_forward;
  e.expansions_backward = p.expansions_backward;
  wire::PlanSolution s = to_wire_solution(daemon, route, sequence, map_version, e, max_path_states);
  s.source(wire::SOURCE_PARTIAL);
  s.reaches_goal(false);
  return s;
}

wire::PlanStatus to_wire_status(const std::string& daemon, const StatusEvent& e) {
  wire::PlanStatus s;
  s.request_id(e.route.request_id);
  s.requester(e.route.requester);
  s.daemon(daemon);
  s.status(e.status);
  s.error_code(e.code);
  s.message(bounded_text(e.message, BIGHA_MAX_MESSAGE_LENGTH));
  s.map_version(e.map_version);
  wire::PlanStatistics st;
  st.solutions(e.solutions);
  st.solutions_dropped(e.solutions_dropped);
  st.best_cost(e.best_cost);
  st.expansions_forward(e.expansions_forward);
  st.expansions_backward(e.expansions_backward);
  st.vertices(e.vertices);
  st.planning_ms(e.planning_ms);
  st.total_ms(e.total_ms);
  st.partial_sent(e.partial_sent);
  s.statistics(st);
  // validate_request capped the request's sample at limits.max_debug_tree_vertices (<= the wire's bound).
  const std::size_t edges = std::min<std::size_t>(e.tree.size(), BIGHA_MAX_TREE_EDGES);
  std::vector<float> xy;
  std::vector<uint8_t> flags;
  xy.reserve(4 * edges);
  flags.reserve(edges);
  for (std::size_t i = 0; i < edges; ++i) {
    const TreeVertex& v = e.tree[i];
    xy.insert(xy.end(), {v.x, v.y, v.parent_x, v.parent_y});
    flags.push_back(static_cast<uint8_t>((v.direction == static_cast<uint8_t>(Direction::kBackward) ? 1 : 0) |
                                         (v.expanded ? 2 : 0)));
  }
  s.tree_xy_m(std::move(xy));
  s.tree_flags(std::move(flags));
  return s;
}

}  // namespace bigha::service
