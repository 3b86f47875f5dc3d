#pragma once
// A path as the planner emits it: states from the exact start to the goal region, the time of each
// state, and the pieces the states make up, so that a validator (path_validator.hpp) can reproduce
// every step and recompute the cost.
//
// Pieces follow one another: piece k runs from states[first] to states[last], the next one starts
// where it ends, the first at state 0 and the last ends at the last state.
//   kEdge        one edge of the search tree: `control` of the model, integrated forward in time
//                from states[first], its integration states in order (the model's edge_samples);
//   kConnection  an exact connection (connection.hpp): each step is one integration step of a
//                control inside the model's limits, recovered from the two states and their times;
//   kBridge      the paper mode's straight bridge across a near-meet (interpolated states, cost a
//                lower bound): NOT a motion of the model; a path with one is not executable.
#include <cstdint>
#include <string_view>
#include <vector>

namespace bigha {

enum class PieceKind : uint8_t { kEdge = 0, kConnection = 1, kBridge = 2 };

inline std::string_view to_string(PieceKind k) {
  switch (k) {
    case PieceKind::kEdge: return "edge";
    case PieceKind::kConnection: return "connection";
    case PieceKind::kBridge: return "bridge";
  }
  return "?";
}

struct PathPiece {
  PieceKind kind = PieceKind::kEdge;
  int32_t control = -1;  // kEdge: the model's control index; else -1
  uint32_t first = 0, last = 0;
  double cost = 0;  // the model's units (metres or seconds)
};

// Where a solution's states come from, counted in search vertices: the Forward branch (root to the
// meeting vertex, both included), the Backward branch (meeting vertex to its root, both included)
// and the connection's states strictly between the two branches' ends.
struct PathDepth {
  uint32_t forward = 0, backward = 0, connection = 0;
  uint32_t total() const { return forward + backward + connection; }
};

template <class State>
struct PlannedPath {
  std::vector<State> states;      // start first; every integration step
  std::vector<double> times_s;    // per state, from the start (0), seconds
  std::vector<PathPiece> pieces;
  double cost = 0;                // the sum of the pieces' costs
  bool executable = true;         // false when a piece is a kBridge
};

}  // namespace bigha
