#include "bigha/core/collision.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bigha {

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

// A pose of a polygon footprint: the same tests as Pose, with the polygon's extents on the world
// axes and its edge normals in place of the rectangle's two axes (the edge normals and the cell's
// two axes are all the separating axes of a convex polygon and a square).
struct FastCollisionChecker::PolygonPose {
  double x, y, c, s;
  double x_lo, x_hi, y_lo, y_hi;  // the polygon's extent on the world axes, relative to (x, y)
  double half_cell;
  int vertices;
  const FastCollisionChecker* checker;
  std::array<double, kMaxFootprintVertices> cell_n;  // half a cell projected on each edge normal
  int col0, col1, row0, row1;

  PolygonPose(const FastCollisionChecker& k, double px, double py, double pc, double ps)
      : x(px), y(py), c(pc), s(ps), vertices(k.vertices_), checker(&k) {
    const GridMap& g = *k.grid_;
    x_lo = y_lo = std::numeric_limits<double>::infinity();
    x_hi = y_hi = -x_lo;
    for (int i = 0; i < vertices; ++i) {
      const double wx = c * k.vu_[i] - s * k.vv_[i], wy = s * k.vu_[i] + c * k.vv_[i];
      x_lo = std::min(x_lo, wx), x_hi = std::max(x_hi, wx);
      y_lo = std::min(y_lo, wy), y_hi = std::max(y_hi, wy);
    }
    half_cell = 0.5 * g.resolution_m;
    for (int i = 0; i < vertices; ++i) {
      const double nx = c * k.nu_[i] - s * k.nv_[i], ny = s * k.nu_[i] + c * k.nv_[i];
      cell_n[i] = half_cell * (std::abs(nx) + std::abs(ny));
    }
    const double inv_res = k.inv_resolution_;
    col0 = static_cast<int>(std::floor((x + x_lo - g.origin_x_m) * inv_res));
    col1 = static_cast<int>(std::floor((x + x_hi - g.origin_x_m) * inv_res));
    row0 = static_cast<int>(std::floor((y + y_lo - g.origin_y_m) * inv_res));
    row1 = static_cast<int>(std::floor((y + y_hi - g.origin_y_m) * inv_res));
  }
  // Whether an interval [centre - half, centre + half] and [lo, hi] are apart (touching is apart).
  static bool apart(double centre, double half, double lo, double hi) { return centre - half >= hi || centre + half <= lo; }
  bool overlaps(const GridMap& g, int col, int row) const {
    const double dx = g.x_of(col) - x;
    const double dy = g.y_of(row) - y;
    if (apart(dx, half_cell, x_lo, x_hi) || apart(dy, half_cell, y_lo, y_hi)) return false;
    const double du = c * dx + s * dy;
    const double dv = -s * dx + c * dy;
    const FastCollisionChecker& k = *checker;
    for (int i = 0; i < vertices; ++i) {
      if (apart(du * k.nu_[i] + dv * k.nv_[i], cell_n[i], k.normal_lo_[i], k.normal_hi_[i])) return false;
    }
    return true;
  }
};

// A motion being checked (motion_free): its two poses and, once cells have to be tested, the grown
// footprints' corners and bounding box, and their convex hull H. Cells are tested a row at a time:
// the cells of a row whose interiors meet H are those whose x-range meets the x-extent of H within
// the row's band (H is convex, so its part in the band is convex too and projects onto an interval).
// Strict comparisons make touching free; H meeting a band only on its border line counts as
// meeting it (a refusal of something that only touches: on the safe side, and of measure zero).
struct FastCollisionChecker::Sweep {
  static constexpr int kMaxRows = 128;  // rows of H whose columns are kept
  // Points whose hull is H: per pose a rectangle's 4 grown corners, or a polygon's vertices each
  // moved by (+-bend, +-bend) in the footprint frame (4 per vertex).
  static constexpr int kMaxPoints = 2 * 4 * kMaxFootprintVertices;
  PlanarPose a, b;
  double bend;
  const FastCollisionChecker* checker;
  bool framed = false;         // corners and bounding box computed (frame())
  int points = 0;
  double px[kMaxPoints], py[kMaxPoints];  // corners of the grown footprints at a and b
  double y0 = 0, y1 = 0;       // H's extent in y, metres
  int col0 = 0, col1 = -1, row0 = 0, row1 = -1;  // cells that H's bounding box overlaps
  int vertices = -1;           // H, counter-clockwise (-1: not built yet)
  double hx[kMaxPoints], hy[kMaxPoints];
  uint64_t cached[kMaxRows / 64] = {};  // which rows' columns are known
  int lo[kMaxRows], hi[kMaxRows];        // per row from row0: columns meeting H (lo > hi: none)

  Sweep(const PlanarPose& pa, const PlanarPose& pb, double bend_m, const FastCollisionChecker& k)
      : a(pa), b(pb), bend(bend_m), checker(&k) {}

  void add_point(const PlanarPose& p, double u, double v) {
    px[points] = p.x + p.c * u - p.s * v;
    py[points] = p.y + p.s * u + p.c * v;
    ++points;
  }
  // The corners and their bounding box, for the first cell test (most motions need none).
  void frame(const GridMap& g, double inv_res) {
    framed = true;
    const FastCollisionChecker& k = *checker;
    if (k.vertices_ == 0) {
      const double hl = 0.5 * k.footprint_.length_m + bend, hw = 0.5 * k.footprint_.width_m + bend;
      for (const PlanarPose* p : {&a, &b}) {
        for (const auto& [u, v] : {std::pair{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}}) add_point(*p, u, v);
      }
    } else {
      for (const PlanarPose* p : {&a, &b}) {
        for (int i = 0; i < k.vertices_; ++i) {
          for (const auto& [du, dv] : {std::pair{bend, bend}, {-bend, bend}, {-bend, -bend}, {bend, -bend}}) {
            add_point(*p, k.vu_[i] + du, k.vv_[i] + dv);
          }
        }
      }
    }
    double x0 = px[0], x1 = px[0];
    y0 = y1 = py[0];
    for (int i = 1; i < points; ++i) {
      x0 = std::min(x0, px[i]), x1 = std::max(x1, px[i]);
      y0 = std::min(y0, py[i]), y1 = std::max(y1, py[i]);
    }
    col0 = static_cast<int>(std::floor((x0 - g.origin_x_m) * inv_res));
    col1 = static_cast<int>(std::floor((x1 - g.origin_x_m) * inv_res));
    row0 = static_cast<int>(std::floor((y0 - g.origin_y_m) * inv_res));
    row1 = static_cast<int>(std::floor((y1 - g.origin_y_m) * inv_res));
  }

  // H by Andrew's monotone chain over the corners (collinear and repeated corners dropped, so a == b
  // gives the footprint), for the first row that holds an obstacle.
  void build_hull() {
    int order[kMaxPoints];
    for (int i = 0; i < points; ++i) order[i] = i;
    std::sort(order, order + points, [&](int i, int j) { return px[i] < px[j] || (px[i] == px[j] && py[i] < py[j]); });
    int hull[2 * kMaxPoints + 1];
    int m = 0;
    auto cross = [&](int o, int p, int q) { return (px[p] - px[o]) * (py[q] - py[o]) - (py[p] - py[o]) * (px[q] - px[o]); };
    for (int i = 0; i < points; ++i) {
      while (m >= 2 && cross(hull[m - 2], hull[m - 1], order[i]) <= 0) --m;
      hull[m++] = order[i];
    }
    for (int i = points - 2, lower = m + 1; i >= 0; --i) {
      while (m >= lower && cross(hull[m - 2], hull[m - 1], order[i]) <= 0) --m;
      hull[m++] = order[i];
    }
    vertices = m - 1;  // the last vertex repeats the first
    for (int i = 0; i < vertices; ++i) hx[i] = px[hull[i]], hy[i] = py[hull[i]];
  }

  // The columns [first, last] of row `row` whose cells' interiors meet H (first > last: none):
  // computed for the rows that hold an obstacle only, once each.
  void columns(const GridMap& g, double inv_res, int row, int& first, int& last) {
    if (vertices < 0) build_hull();
    const int slot = row - row0;
    const bool cacheable = slot >= 0 && slot < kMaxRows;
    if (cacheable && (cached[slot >> 6] >> (slot & 63) & 1)) {
      first = lo[slot], last = hi[slot];
      return;
    }
    const double band_lo = g.origin_y_m + row * g.resolution_m, band_hi = band_lo + g.resolution_m;
    double xl = std::numeric_limits<double>::infinity(), xr = -xl;
    for (int i = 0; i < vertices; ++i) {
      const int j = i + 1 == vertices ? 0 : i + 1;
      const double ya = hy[i], yb = hy[j];
      if (std::max(ya, yb) < band_lo || std::min(ya, yb) > band_hi) continue;
      if (ya == yb) {
        xl = std::min({xl, hx[i], hx[j]}), xr = std::max({xr, hx[i], hx[j]});
        continue;
      }
      // The part of the edge inside the band: where y crosses band_lo and band_hi.
      const double inv = 1.0 / (yb - ya);
      double t0 = (band_lo - ya) * inv, t1 = (band_hi - ya) * inv;
      if (t0 > t1) std::swap(t0, t1);
      t0 = std::max(t0, 0.0), t1 = std::min(t1, 1.0);
      const double xa = hx[i] + t0 * (hx[j] - hx[i]), xb = hx[i] + t1 * (hx[j] - hx[i]);
      xl = std::min({xl, xa, xb}), xr = std::max({xr, xa, xb});
    }
    if (xl < xr) {
      // Cell c spans [origin + c res, origin + (c + 1) res]: it meets (xl, xr) with both
      // comparisons strict.
      first = static_cast<int>(std::floor((xl - g.origin_x_m) * inv_res));
      last = static_cast<int>(std::ceil((xr - g.origin_x_m) * inv_res)) - 1;
    } else {
      first = 1, last = 0;
    }
    if (cacheable) {
      lo[slot] = first, hi[slot] = last;
      cached[slot >> 6] |= 1ull << (slot & 63);
    }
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
  if (footprint_.is_polygon()) {
    if (const auto e = normalize_footprint(footprint_)) {
      throw std::invalid_argument("FastCollisionChecker: footprint " + e->text());
    }
    vertices_ = static_cast<int>(footprint_.polygon_m.size());
    for (int i = 0; i < vertices_; ++i) vu_[i] = footprint_.polygon_m[i][0], vv_[i] = footprint_.polygon_m[i][1];
    for (int i = 0; i < vertices_; ++i) {
      // Counter-clockwise: the outward normal of edge i -> i + 1 is its direction turned clockwise.
      const int j = i + 1 == vertices_ ? 0 : i + 1;
      const double eu = vu_[j] - vu_[i], ev = vv_[j] - vv_[i], len = std::hypot(eu, ev);
      nu_[i] = ev / len, nv_[i] = -eu / len;
      normal_lo_[i] = std::numeric_limits<double>::infinity(), normal_hi_[i] = -normal_lo_[i];
      for (int q = 0; q < vertices_; ++q) {
        const double t = vu_[q] * nu_[i] + vv_[q] * nv_[i];
        normal_lo_[i] = std::min(normal_lo_[i], t), normal_hi_[i] = std::max(normal_hi_[i], t);
      }
    }
  }
  const FootprintBox box = footprint_.bounding_box_m();
  box_u_ = 0.5 * (box.u_min_m + box.u_max_m);
  box_v_ = 0.5 * (box.v_min_m + box.v_max_m);
  box_half_u_ = 0.5 * footprint_.length_m;  // a polygon's length_m and width_m: its box's extents
  box_half_v_ = 0.5 * footprint_.width_m;
  box_u_lo_ = box_u_ - box_half_u_;
  // The farthest point of the box from the origin: pieces of the box lie within it.
  const double box_reach = std::hypot(std::max(std::abs(box.u_min_m), std::abs(box.u_max_m)),
                                      std::max(std::abs(box.v_min_m), std::abs(box.v_max_m)));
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
    double half_u = box_half_u_ / pieces_, half_v = box_half_v_;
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
  // Leaves reach at most the box's reach + leaf reach from a centre inside the map (the rectangle:
  // its circumscribed radius): the mask must hold those cells (with cells to spare for rounding) and
  // a leaf's row must fit one mask query.
  const double leaf_reach = levels_[leaf_depth_].reach;
  use_mask_ = !mask_->empty() && (box_reach + leaf_reach) * inv_resolution_ + 2 <= ObstacleMask::kPad &&
              2 * leaf_reach * inv_resolution_ + 3 <= ObstacleMask::kMaxRun;
  if (!use_mask_) build_levels(g.resolution_m);
}

bool FastCollisionChecker::is_free(double x_m, double y_m, double theta_rad) const {
  if (!contains(x_m, y_m) || !std::isfinite(theta_rad)) return false;
  const double clearance = field_->clearance_m(x_m, y_m);
  if (clearance >= circumscribed_m_) return true;
  return pose_free(x_m, y_m, std::cos(theta_rad), std::sin(theta_rad));
}

bool FastCollisionChecker::is_free(double x_m, double y_m, double cos_theta, double sin_theta) const {
  if (!contains(x_m, y_m) || !std::isfinite(cos_theta) || !std::isfinite(sin_theta)) return false;
  const double clearance = field_->clearance_m(x_m, y_m);
  if (clearance >= circumscribed_m_) return true;
  return pose_free(x_m, y_m, cos_theta, sin_theta);
}

bool FastCollisionChecker::is_free_with_clearance(double x_m, double y_m, double cos_theta, double sin_theta,
                                                  double clearance_m) const {
  if (!contains(x_m, y_m) || !std::isfinite(cos_theta) || !std::isfinite(sin_theta)) return false;
  if (clearance_m >= circumscribed_m_) return true;
  return pose_free(x_m, y_m, cos_theta, sin_theta);
}

// The pieces hierarchy for the footprint's shape (the rectangle keeps its own two-axis test).
bool FastCollisionChecker::pose_free(double x_m, double y_m, double cos_theta, double sin_theta) const {
  if (vertices_ == 0) return pieces_free(Pose(*grid_, inv_resolution_, x_m, y_m, cos_theta, sin_theta, footprint_));
  return pieces_free(PolygonPose(*this, x_m, y_m, cos_theta, sin_theta));
}

// A piece is proven free by the clearance at its centre, or split in two, or, at the leaf depth,
// checked cell by cell. (cu, cv): piece centre in the footprint's frame (u along the heading, v
// across). The pieces tile the footprint's bounding box: a piece proven free proves the part of the
// footprint inside it free, and a leaf's cells are tested against the whole footprint.
template <class P>
bool FastCollisionChecker::pieces_free(const P& pose) const {
  const double piece_half_u = levels_[0].half_u;
  for (int i = 0; i < pieces_; ++i) {
    if (!piece_free(pose, box_u_lo_ + (2 * i + 1) * piece_half_u, box_v_, 0)) return false;
  }
  return true;
}

template <class P>
bool FastCollisionChecker::piece_free(const P& pose, double cu, double cv, int depth) const {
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
// whole footprint with the separating-axis theorem.
template <class P>
bool FastCollisionChecker::cells_free(const P& pose, double px, double py, double reach) const {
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
template <class P>
bool FastCollisionChecker::masked_cells_free(const P& pose, double px, double py, double reach) const {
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
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double half_move = 0.5 * std::sqrt(dx * dx + dy * dy);
  if (field_->clearance_m(0.5 * (a.x + b.x), 0.5 * (a.y + b.y)) >= circumscribed_m_ + half_move + bend_m) return true;
  // A polygon's bounding box is a rectangle centred off the origin: the box test runs on its centres.
  auto box_pose = [&](const PlanarPose& p) {
    return PlanarPose{p.x + p.c * box_u_ - p.s * box_v_, p.y + p.s * box_u_ + p.c * box_v_, p.c, p.s};
  };
  if (vertices_ == 0 ? axis_cover_free(a, b, bend_m) : axis_cover_free(box_pose(a), box_pose(b), bend_m)) return true;
  Sweep sweep(a, b, bend_m, *this);
  const double piece_half_u = levels_[0].half_u;
  for (int i = 0; i < pieces_; ++i) {
    if (!sweep_piece_free(sweep, box_u_lo_ + (2 * i + 1) * piece_half_u, box_v_, 0)) return false;
  }
  return true;
}

// H lies in the box B aligned with the mean heading of a and b that holds both grown footprints
// (a and b: the centres of the footprint's bounding box, which holds a polygon).
// Discs of clearance centred on B's long axis prove B free where they cover its whole width: a disc
// of radius c at the axis covers the slice of B within sqrt(c^2 - w^2) of it along the axis (w: B's
// half width). Walks the axis from one end, each look-up placed so that its disc, if the clearance
// there is what the last one found, reaches back to the covered part; gives up (false: not proven)
// after a few look-ups that leave a gap, or where the clearance does not reach across B. Near a
// wall parallel to the motion (a street) this proves most motions with 3 to 5 look-ups.
bool FastCollisionChecker::axis_cover_free(const PlanarPose& a, const PlanarPose& b, double bend_m) const {
  double mc = a.c + b.c, ms = a.s + b.s;
  const double norm = std::sqrt(mc * mc + ms * ms);
  if (!(norm > 1.0)) return false;  // the headings differ by more than 120 degrees: not a thin box
  mc /= norm, ms /= norm;
  // Each footprint is turned by +-delta from the mean heading: its extents along and across it.
  const double cos_d = a.c * mc + a.s * ms, sin_d = std::abs(a.s * mc - a.c * ms);
  const double hl = box_half_u_ + bend_m, hw = box_half_v_ + bend_m;
  const double eu = hl * cos_d + hw * sin_d, ev = hl * sin_d + hw * cos_d;
  const double ua = a.x * mc + a.y * ms, va = -a.x * ms + a.y * mc;
  const double ub = b.x * mc + b.y * ms, vb = -b.x * ms + b.y * mc;
  const double u_lo = std::min(ua, ub) - eu, u_hi = std::max(ua, ub) + eu;
  const double v_mid = 0.5 * (va + vb), w = 0.5 * std::abs(va - vb) + ev;
  const double w2 = w * w;
  double covered = u_lo, reach = 0.5 * w;  // reach: the last disc's half chord (a first guess)
  for (int tries = 0; tries < 8; ++tries) {
    const double u = covered + reach;
    const double c = field_->clearance_m(u * mc - v_mid * ms, u * ms + v_mid * mc);
    if (!(c > w)) return false;
    const double h = std::sqrt(c * c - w2);
    if (u - h <= covered) {
      covered = u + h;
      if (covered >= u_hi) return true;
      reach = h;
    } else {
      reach = 0.9 * h;  // a gap: closer
    }
  }
  return false;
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
  const double dx = bx - ax, dy = by - ay;
  const double mx = 0.5 * (ax + bx), my = 0.5 * (ay + by);
  const double reach = l.reach + 0.5 * std::sqrt(dx * dx + dy * dy) + sweep.bend;
  if (field_->clearance_m(mx, my) >= reach) return true;
  if (depth == leaf_depth_) return sweep_cells_free(sweep, mx, my, reach);
  if (l.split_u) {
    return sweep_piece_free(sweep, cu - 0.5 * l.half_u, cv, depth + 1) && sweep_piece_free(sweep, cu + 0.5 * l.half_u, cv, depth + 1);
  }
  return sweep_piece_free(sweep, cu, cv - 0.5 * l.half_v, depth + 1) && sweep_piece_free(sweep, cu, cv + 0.5 * l.half_v, depth + 1);
}

// Every obstacle cell (outside the map included) within `reach` of (px, py) whose interior meets H, a
// row at a time: rows of the obstacle mask without an obstacle need no geometry. Where the mask does
// not cover a row (or the run is too long for one query), the grid answers.
bool FastCollisionChecker::sweep_cells_free(Sweep& sweep, double px, double py, double reach) const {
  const GridMap& g = *grid_;
  if (!sweep.framed) sweep.frame(g, inv_resolution_);
  const int c0 = std::max(sweep.col0, static_cast<int>(std::floor((px - reach - g.origin_x_m) * inv_resolution_)));
  const int c1 = std::min(sweep.col1, static_cast<int>(std::floor((px + reach - g.origin_x_m) * inv_resolution_)));
  const int r0 = std::max(sweep.row0, static_cast<int>(std::floor((py - reach - g.origin_y_m) * inv_resolution_)));
  const int r1 = std::min(sweep.row1, static_cast<int>(std::floor((py + reach - g.origin_y_m) * inv_resolution_)));
  if (c0 > c1) return true;
  const bool one_run = !mask_->empty() && c1 - c0 < ObstacleMask::kMaxRun;
  for (int r = r0; r <= r1; ++r) {
    int first, last;
    if (one_run && mask_->covers(c0, c1, r)) {
      const uint64_t bits = mask_->run(c0, c1, r);
      if (bits == 0) continue;
      sweep.columns(g, inv_resolution_, r, first, last);
      first = std::max(first, c0), last = std::min(last, c1);
      if (first <= last && ((bits >> (first - c0)) & (~0ull >> (63 - (last - first)))) != 0) return false;
      continue;
    }
    sweep.columns(g, inv_resolution_, r, first, last);
    first = std::max(first, c0), last = std::min(last, c1);
    for (int c = first; c <= last; ++c) {
      if (!g.is_free_cell(c, r)) return false;
    }
  }
  return true;
}

}  // namespace bigha
