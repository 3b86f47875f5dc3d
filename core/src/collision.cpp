#include "bigha/core/collision.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace bigha {

double Footprint::circumscribed_radius_m() const { return 0.5 * std::hypot(length_m, width_m); }

// A pose being checked, with what the separating-axis tests of its cells share.
struct FastCollisionChecker::Pose {
  double x, y, c, s;         // centre and heading cosine/sine
  double half_len, half_wid;
  double ext_x, ext_y;       // footprint extent projected on the world axes (for the cells' axes)
  double cell_u;             // half a cell projected on the footprint's axes
  double half_cell;
  int col0, col1, row0, row1;  // cells that the footprint's bounding box overlaps

  Pose(const GridMap& g, double inv_res, double px, double py, double pc, double ps, const Footprint& f)
      : x(px), y(py), c(pc), s(ps), half_len(0.5 * f.length_m), half_wid(0.5 * f.width_m) {
    ext_x = std::abs(c) * half_len + std::abs(s) * half_wid;
    ext_y = std::abs(s) * half_len + std::abs(c) * half_wid;
    half_cell = 0.5 * g.resolution_m;
    cell_u = half_cell * (std::abs(c) + std::abs(s));
    col0 = static_cast<int>(std::floor((x - ext_x - g.origin_x_m) * inv_res));
    col1 = static_cast<int>(std::floor((x + ext_x - g.origin_x_m) * inv_res));
    row0 = static_cast<int>(std::floor((y - ext_y - g.origin_y_m) * inv_res));
    row1 = static_cast<int>(std::floor((y + ext_y - g.origin_y_m) * inv_res));
  }
  // Separating axes of the footprint and cell (col, row): whether they overlap (more than touch).
  bool overlaps(const GridMap& g, int col, int row) const {
    const double dx = g.x_of(col) - x;
    const double dy = g.y_of(row) - y;
    if (separated(std::abs(dx), ext_x + half_cell) || separated(std::abs(dy), ext_y + half_cell)) return false;
    const double du = c * dx + s * dy;
    const double dv = -s * dx + c * dy;
    return !(separated(std::abs(du), half_len + cell_u) || separated(std::abs(dv), half_wid + cell_u));
  }
};

// A motion being checked (motion_free): its two poses, the grown footprints' corners, their
// bounding box, and, once a cell has to be tested, their convex hull H as edges with outward
// normals. A cell is apart from H when it is apart from the bounding box or beyond one of H's
// edges (separating axes of two convex polygons: the cell's axes and H's edge normals).
struct FastCollisionChecker::Sweep {
  PlanarPose a, b;
  double bend;
  double half_cell;
  double px[8], py[8];         // corners of the grown footprints at a and b
  double x0, x1, y0, y1;       // bounding box of H, metres
  int col0, col1, row0, row1;  // cells that the bounding box overlaps
  int edges = -1;              // H's edges (-1: not built yet)
  double nx[8], ny[8], offset[8], cell_reach[8];  // per edge: outward normal, n . vertex, half a cell on n

  Sweep(const GridMap& g, double inv_res, const PlanarPose& pa, const PlanarPose& pb, double bend_m, const Footprint& f)
      : a(pa), b(pb), bend(bend_m), half_cell(0.5 * g.resolution_m) {
    const double hl = 0.5 * f.length_m + bend_m, hw = 0.5 * f.width_m + bend_m;
    int k = 0;
    for (const PlanarPose* p : {&a, &b}) {
      for (const auto& [u, v] : {std::pair{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}}) {
        px[k] = p->x + p->c * u - p->s * v;
        py[k] = p->y + p->s * u + p->c * v;
        ++k;
      }
    }
    x0 = x1 = px[0];
    y0 = y1 = py[0];
    for (int i = 1; i < 8; ++i) {
      x0 = std::min(x0, px[i]), x1 = std::max(x1, px[i]);
      y0 = std::min(y0, py[i]), y1 = std::max(y1, py[i]);
    }
    col0 = static_cast<int>(std::floor((x0 - g.origin_x_m) * inv_res));
    col1 = static_cast<int>(std::floor((x1 - g.origin_x_m) * inv_res));
    row0 = static_cast<int>(std::floor((y0 - g.origin_y_m) * inv_res));
    row1 = static_cast<int>(std::floor((y1 - g.origin_y_m) * inv_res));
  }

  // H by Andrew's monotone chain over the 8 corners, counter-clockwise; collinear and repeated
  // corners dropped (a == b gives the rectangle).
  void build_hull() {
    int order[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    std::sort(order, order + 8, [&](int i, int j) { return px[i] < px[j] || (px[i] == px[j] && py[i] < py[j]); });
    int hull[17];
    int m = 0;
    auto cross = [&](int o, int p, int q) { return (px[p] - px[o]) * (py[q] - py[o]) - (py[p] - py[o]) * (px[q] - px[o]); };
    for (int i = 0; i < 8; ++i) {
      while (m >= 2 && cross(hull[m - 2], hull[m - 1], order[i]) <= 0) --m;
      hull[m++] = order[i];
    }
    for (int i = 6, lower = m + 1; i >= 0; --i) {
      while (m >= lower && cross(hull[m - 2], hull[m - 1], order[i]) <= 0) --m;
      hull[m++] = order[i];
    }
    edges = m - 1;  // the last vertex repeats the first
    for (int e = 0; e < edges; ++e) {
      const int p = hull[e], q = hull[e + 1];
      // Counter-clockwise: the outward normal of p -> q is the edge direction turned clockwise.
      nx[e] = py[q] - py[p];
      ny[e] = px[p] - px[q];
      offset[e] = nx[e] * px[p] + ny[e] * py[p];
      cell_reach[e] = half_cell * (std::abs(nx[e]) + std::abs(ny[e]));
    }
  }

  bool overlaps(const GridMap& g, int col, int row) {
    const double cx = g.x_of(col), cy = g.y_of(row);
    if (separated(x0 - cx, half_cell) || separated(cx - x1, half_cell) || separated(y0 - cy, half_cell) ||
        separated(cy - y1, half_cell)) {
      return false;
    }
    if (edges < 0) build_hull();
    for (int e = 0; e < edges; ++e) {
      if (separated(nx[e] * cx + ny[e] * cy - offset[e], cell_reach[e])) return false;
    }
    return true;
  }
};

namespace {
// Pieces up to this diameter, in cells, are checked against the obstacle mask directly: a row of the
// mask costs about as much as one more split, and most of a piece's rows hold no obstacle. Without
// the mask, pieces are split down to a cell, as the cell-by-cell test is slower.
constexpr double kMaskLeafCells = 11.0;
}  // namespace

FastCollisionChecker::FastCollisionChecker(MapSnapshotPtr map, Footprint footprint)
    : map_(std::move(map)),
      grid_(&map_->grid),
      field_(&map_->clearance),
      mask_(&map_->obstacles),
      footprint_(footprint),
      circumscribed_m_(footprint.circumscribed_radius_m()) {
  const GridMap& g = *grid_;
  x_lo_ = g.origin_x_m;
  y_lo_ = g.origin_y_m;
  x_hi_ = g.origin_x_m + g.width_m();
  y_hi_ = g.origin_y_m + g.height_m();
  inv_resolution_ = 1.0 / g.resolution_m;
  // First split along the long axis into near-square pieces (a 2.6 x 1.6 car gives two), then halve
  // the longer side of a piece per depth down to the leaf size (or kMaxDepth).
  pieces_ = std::max(1, static_cast<int>(std::lround(footprint_.length_m / footprint_.width_m)));
  auto build_levels = [&](double leaf_size_m) {
    double half_u = 0.5 * footprint_.length_m / pieces_, half_v = 0.5 * footprint_.width_m;
    leaf_depth_ = kMaxDepth;
    for (int d = 0; d <= kMaxDepth; ++d) {
      Level& l = levels_[d];
      l.half_u = half_u;
      l.half_v = half_v;
      l.reach = std::sqrt(half_u * half_u + half_v * half_v);
      l.split_u = half_u >= half_v;
      if (2 * l.reach <= leaf_size_m) {
        leaf_depth_ = d;
        break;
      }
      (l.split_u ? half_u : half_v) *= 0.5;
    }
  };
  build_levels(kMaskLeafCells * g.resolution_m);
  // Leaves reach at most circumscribed + leaf reach from a centre inside the map: the mask must hold
  // those cells (with cells to spare for rounding) and a leaf's row must fit one mask query.
  const double leaf_reach = levels_[leaf_depth_].reach;
  use_mask_ = !mask_->empty() && (circumscribed_m_ + leaf_reach) * inv_resolution_ + 2 <= ObstacleMask::kPad &&
              2 * leaf_reach * inv_resolution_ + 3 <= ObstacleMask::kMaxRun;
  if (!use_mask_) build_levels(g.resolution_m);
}

bool FastCollisionChecker::is_free(double x_m, double y_m, double theta_rad) const {
  if (!contains(x_m, y_m) || !std::isfinite(theta_rad)) return false;
  const double clearance = field_->clearance_m(x_m, y_m);
  if (clearance >= circumscribed_m_) return true;
  return pieces_free(Pose(*grid_, inv_resolution_, x_m, y_m, std::cos(theta_rad), std::sin(theta_rad), footprint_));
}

bool FastCollisionChecker::is_free(double x_m, double y_m, double cos_theta, double sin_theta) const {
  if (!contains(x_m, y_m) || !std::isfinite(cos_theta) || !std::isfinite(sin_theta)) return false;
  const double clearance = field_->clearance_m(x_m, y_m);
  if (clearance >= circumscribed_m_) return true;
  return pieces_free(Pose(*grid_, inv_resolution_, x_m, y_m, cos_theta, sin_theta, footprint_));
}

bool FastCollisionChecker::is_free_with_clearance(double x_m, double y_m, double cos_theta, double sin_theta,
                                                  double clearance_m) const {
  if (!contains(x_m, y_m) || !std::isfinite(cos_theta) || !std::isfinite(sin_theta)) return false;
  if (clearance_m >= circumscribed_m_) return true;
  return pieces_free(Pose(*grid_, inv_resolution_, x_m, y_m, cos_theta, sin_theta, footprint_));
}

// A piece is proven free by the clearance at its centre, or split in two, or, at the leaf depth,
// checked cell by cell. (cu, cv): piece centre in the footprint's frame (u along the heading, v
// across).
bool FastCollisionChecker::pieces_free(const Pose& pose) const {
  const double piece_half_u = levels_[0].half_u;
  for (int i = 0; i < pieces_; ++i) {
    if (!piece_free(pose, -pose.half_len + (2 * i + 1) * piece_half_u, 0.0, 0)) return false;
  }
  return true;
}

bool FastCollisionChecker::piece_free(const Pose& pose, double cu, double cv, int depth) const {
  const Level& l = levels_[depth];
  const double px = pose.x + pose.c * cu - pose.s * cv;
  const double py = pose.y + pose.s * cu + pose.c * cv;
  if (field_->clearance_m(px, py) >= l.reach) return true;
  if (depth == leaf_depth_) return use_mask_ ? masked_cells_free(pose, px, py, l.reach) : cells_free(pose, px, py, l.reach);
  // Split the longer side in two.
  if (l.split_u) {
    return piece_free(pose, cu - 0.5 * l.half_u, cv, depth + 1) && piece_free(pose, cu + 0.5 * l.half_u, cv, depth + 1);
  }
  return piece_free(pose, cu, cv - 0.5 * l.half_v, depth + 1) && piece_free(pose, cu, cv + 0.5 * l.half_v, depth + 1);
}

// Every obstacle cell (outside the map included) within `reach` of (px, py) is tested against the
// whole footprint rectangle with the separating-axis theorem.
bool FastCollisionChecker::cells_free(const Pose& pose, double px, double py, double reach) const {
  const GridMap& g = *grid_;
  const int c0 = g.col_of(px - reach), c1 = g.col_of(px + reach);
  const int r0 = g.row_of(py - reach), r1 = g.row_of(py + reach);
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      if (g.is_free_cell(c, r)) continue;
      if (pose.overlaps(g, c, r)) return false;  // no separating axis: the cell overlaps the footprint
    }
  }
  return true;
}

// cells_free with the obstacle mask: free cells are skipped a row at a time.
bool FastCollisionChecker::masked_cells_free(const Pose& pose, double px, double py, double reach) const {
  const GridMap& g = *grid_;
  // The piece's neighbourhood, clipped to the footprint's bounding box (no other cell can overlap).
  const int c0 = std::max(pose.col0, static_cast<int>(std::floor((px - reach - g.origin_x_m) * inv_resolution_)));
  const int c1 = std::min(pose.col1, static_cast<int>(std::floor((px + reach - g.origin_x_m) * inv_resolution_)));
  const int r0 = std::max(pose.row0, static_cast<int>(std::floor((py - reach - g.origin_y_m) * inv_resolution_)));
  const int r1 = std::min(pose.row1, static_cast<int>(std::floor((py + reach - g.origin_y_m) * inv_resolution_)));
  if (c0 > c1) return true;
  for (int r = r0; r <= r1; ++r) {
    uint64_t bits = mask_->run(c0, c1, r);
    while (bits != 0) {
      if (pose.overlaps(g, c0 + std::countr_zero(bits), r)) return false;
      bits &= bits - 1;
    }
  }
  return true;
}

}  // namespace bigha

namespace bigha {

bool FastCollisionChecker::motion_free(const PlanarPose& a, const PlanarPose& b, double bend_m) const {
  if (!contains(a.x, a.y) || !contains(b.x, b.y) || !std::isfinite(a.c) || !std::isfinite(a.s) || !std::isfinite(b.c) ||
      !std::isfinite(b.s) || !(bend_m >= 0)) {
    return false;
  }
  // H lies within R + |ab| / 2 + bend of the midpoint of the centres.
  const double half_move = 0.5 * std::hypot(b.x - a.x, b.y - a.y);
  if (field_->clearance_m(0.5 * (a.x + b.x), 0.5 * (a.y + b.y)) >= circumscribed_m_ + half_move + bend_m) return true;
  Sweep sweep(*grid_, inv_resolution_, a, b, bend_m, footprint_);
  const double piece_half_u = levels_[0].half_u;
  for (int i = 0; i < pieces_; ++i) {
    if (!sweep_piece_free(sweep, -0.5 * footprint_.length_m + (2 * i + 1) * piece_half_u, 0.0, 0)) return false;
  }
  return true;
}

// A piece of the footprint at (cu, cv) in the footprint's frame, swept: at a, at b and in between
// (within bend of the segment of each of its points) it lies within reach + |its centre's move| / 2
// + bend of the midpoint of its centre's two positions. Proven free there by the clearance field,
// or split, or at the leaf depth checked cell by cell against the whole of H.
bool FastCollisionChecker::sweep_piece_free(Sweep& sweep, double cu, double cv, int depth) const {
  const Level& l = levels_[depth];
  const PlanarPose& a = sweep.a;
  const PlanarPose& b = sweep.b;
  const double ax = a.x + a.c * cu - a.s * cv, ay = a.y + a.s * cu + a.c * cv;
  const double bx = b.x + b.c * cu - b.s * cv, by = b.y + b.s * cu + b.c * cv;
  const double mx = 0.5 * (ax + bx), my = 0.5 * (ay + by);
  const double reach = l.reach + 0.5 * std::hypot(bx - ax, by - ay) + sweep.bend;
  if (field_->clearance_m(mx, my) >= reach) return true;
  if (depth == leaf_depth_) return sweep_cells_free(sweep, mx, my, reach);
  if (l.split_u) {
    return sweep_piece_free(sweep, cu - 0.5 * l.half_u, cv, depth + 1) && sweep_piece_free(sweep, cu + 0.5 * l.half_u, cv, depth + 1);
  }
  return sweep_piece_free(sweep, cu, cv - 0.5 * l.half_v, depth + 1) && sweep_piece_free(sweep, cu, cv + 0.5 * l.half_v, depth + 1);
}

// Every obstacle cell (outside the map included) within `reach` of (px, py) and inside H's bounding
// box is tested against H. The obstacle mask serves rows in runs of up to kMaxRun cells where it
// covers them; elsewhere the grid answers cell by cell.
bool FastCollisionChecker::sweep_cells_free(Sweep& sweep, double px, double py, double reach) const {
  const GridMap& g = *grid_;
  const int c0 = std::max(sweep.col0, static_cast<int>(std::floor((px - reach - g.origin_x_m) * inv_resolution_)));
  const int c1 = std::min(sweep.col1, static_cast<int>(std::floor((px + reach - g.origin_x_m) * inv_resolution_)));
  const int r0 = std::max(sweep.row0, static_cast<int>(std::floor((py - reach - g.origin_y_m) * inv_resolution_)));
  const int r1 = std::min(sweep.row1, static_cast<int>(std::floor((py + reach - g.origin_y_m) * inv_resolution_)));
  for (int r = r0; r <= r1; ++r) {
    for (int start = c0; start <= c1; start += ObstacleMask::kMaxRun) {
      const int end = std::min(c1, start + ObstacleMask::kMaxRun - 1);
      if (!mask_->empty() && mask_->covers(start, end, r)) {
        uint64_t bits = mask_->run(start, end, r);
        while (bits != 0) {
          if (sweep.overlaps(g, start + std::countr_zero(bits), r)) return false;
          bits &= bits - 1;
        }
        continue;
      }
      for (int c = start; c <= end; ++c) {
        if (!g.is_free_cell(c, r) && sweep.overlaps(g, c, r)) return false;
      }
    }
  }
  return true;
}

}  // namespace bigha
