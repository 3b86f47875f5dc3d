#include "bigha/core/models/reeds_shepp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <vector>

#include "bigha/core/angles.hpp"

// Notation of Reeds & Shepp (1990), section 8: the goal (x, y, phi) is expressed in the start's frame
// with unit turning radius; a word such as L R L is a left arc, a right arc, a left arc, with signed
// segment lengths t, u, v (radians for arcs, metres for straights; negative = driven backwards).
// Each base formula solves one word for a goal; the other words of its family follow from the
// symmetries applied to the goal:
//   time-flip (x, y, phi) -> (-x, y, -phi): the same word with every segment driven the other way,
//   reflect   (x, y, phi) -> (x, -y, -phi): left and right swapped,
//   backwards (x, y, phi) -> (x cos phi + y sin phi, x sin phi - y cos phi, phi): the word read in
//             reverse order (only needed for the asymmetric families CCC and CCSC).
//
// Robustness: the published formulas also test the signs of t, u, v to tell the words apart (for
// instance L+S+L+ needs t, v >= 0). Those tests only classify; each formula's (t, u, v) solves the
// endpoint equations exactly whatever the signs, so every candidate is the length of a real path and
// the minimum over all of them is still the optimum. Dropping the sign tests avoids the failure of
// the classic code where rounding makes the optimal word's zero-length segment slightly negative
// (e.g. L+S+ with a tiny straight) and the word is rejected.
//
// Speed: before a formula's trigonometry, a lower bound of its length (straight part, fixed quarter
// turns, and the net turning the word must do: arcs sum to phi modulo 2pi) is compared with the
// best length so far, so most words cost a square root and a comparison.

namespace bigha {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kHalfPi = 0.5 * kPi;

// Wraps to [-pi, pi]. Arguments here are sums of a few angles in [-pi, pi] (finite, checked at the
// entry), so each loop runs at most a couple of times; cheaper than fmod on this hot path.
inline double mod2pi(double a) {
  while (a > kPi) a -= kTwoPi;
  while (a < -kPi) a += kTwoPi;
  return a;
}

// atan2 to within a few ulp, about three times faster than libm's (which dominated the profile: up to
// ~15 calls per length). Reduction to z = min/max in [0, 1], then atan(z) = atan(c) + atan(r) with
// c = k/8 the nearest table point and r = (z - c) / (1 + z c), |r| <= 1/16, where the Taylor series to
// r^13 leaves an error below 1e-19. Returns 0 for (0, 0).
// atan(k / 8), k = 0..8 (correctly rounded doubles).
constexpr double kAtanTable[9] = {0.0,
                                  0.12435499454676144,
                                  0.24497866312686414,
                                  0.35877067027057225,
                                  0.4636476090008061,
                                  0.5585993153435624,
                                  0.6435011087932844,
                                  0.7188299996216245,
                                  0.7853981633974483};

inline double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const bool steep = ay > ax;
  const double hi = steep ? ay : ax, lo = steep ? ax : ay;
  if (hi == 0) return 0.0;
  const double z = lo / hi;
  const int k = static_cast<int>(z * 8.0 + 0.5);
  const double c = k * 0.125;
  const double r = (z - c) / (1.0 + z * c);
  const double r2 = r * r;
  const double poly =
      r * (1.0 + r2 * (-1.0 / 3 + r2 * (1.0 / 5 + r2 * (-1.0 / 7 + r2 * (1.0 / 9 + r2 * (-1.0 / 11 + r2 * (1.0 / 13)))))));
  double a = kAtanTable[k] + poly;
  if (steep) a = kHalfPi - a;
  if (x < 0) a = kPi - a;
  return y < 0 ? -a : a;
}

// asin and acos through the same atan2; 1 - z^2 is formed as (1 - z)(1 + z) to keep its precision
// near |z| = 1.
inline double fast_asin(double z) { return fast_atan2(z, std::sqrt(std::max(0.0, (1.0 - z) * (1.0 + z)))); }
inline double fast_acos(double z) { return fast_atan2(std::sqrt(std::max(0.0, (1.0 - z) * (1.0 + z))), z); }

enum Word : uint8_t { kLSL, kLSR, kLRL, kLRLRa, kLRLRb, kLRSL, kLRSR, kLRSLR };
enum Transform : uint8_t { kTimeflip = 1, kReflect = 2, kBackwards = 4 };

// The goal in one transformed start frame, with the two circle-centre offsets that the formulas share:
//   "m": (xi, eta) = (x - sin phi, y - 1 + cos phi)   (words ending on a left arc)
//   "p": (xi, eta) = (x + sin phi, y - 1 - cos phi)   (words ending on a right arc)
struct Frame {
  double phi;
  double m_xi, m_eta, m_rho2, m_rho;
  double p_xi, p_eta, p_rho2, p_rho;
  double turn;       // |phi| wrapped: the least total arc of words whose arcs sum to phi
  double turn_half;  // |phi - pi/2| wrapped: the same for words with one fixed quarter turn R-(pi/2)
  uint8_t transform;
};

inline Frame make_frame(double x, double y, double phi, double sphi, double cphi, uint8_t transform) {
  Frame f;
  f.phi = phi;
  f.m_xi = x - sphi;
  f.m_eta = y - 1.0 + cphi;
  f.m_rho2 = f.m_xi * f.m_xi + f.m_eta * f.m_eta;
  f.m_rho = std::sqrt(f.m_rho2);
  f.p_xi = x + sphi;
  f.p_eta = y - 1.0 - cphi;
  f.p_rho2 = f.p_xi * f.p_xi + f.p_eta * f.p_eta;
  f.p_rho = std::sqrt(f.p_rho2);
  f.turn = std::abs(mod2pi(phi));
  f.turn_half = std::abs(mod2pi(phi - kHalfPi));
  f.transform = transform;
  return f;
}

// Sinks receive every candidate word. The length sink keeps the minimum; with a floor it stops as
// soon as a candidate is no longer than the floor (the caller only needs the length above it): it
// then sets best to -infinity, which makes every remaining word's bound test fail at once.
struct LengthSink {
  double best = kInf;
  double floor = -kInf;
  double found = kInf;
  void offer(double length, Word, uint8_t, double, double, double) {
    if (length < best) {
      best = length;
      if (length <= floor) {
        found = length;
        best = -kInf;
      }
    }
  }
  double result() const { return best == -kInf ? found : best; }
};

struct PathSink {
  double best = kInf;
  Word word = kLSL;
  uint8_t transform = 0;
  double t = 0, u = 0, v = 0;
  void offer(double length, Word w, uint8_t tr, double tt, double uu, double vv) {
    if (length < best) {
      best = length;
      word = w;
      transform = tr;
      t = tt;
      u = uu;
      v = vv;
    }
  }
};

// Keeps every candidate: the words a connection tries in order of length when the shortest one
// collides. best stays infinite, so no bound test prunes a word.
struct AllPathsSink {
  static constexpr double best = kInf;
  struct Candidate {
    Word word;
    uint8_t transform;
    double t, u, v;
  };
  std::vector<Candidate> candidates;
  void offer(double, Word w, uint8_t tr, double tt, double uu, double vv) { candidates.push_back({w, tr, tt, uu, vv}); }
};

// --- CSC (formulas 8.1 and 8.2) -------------------------------------------------------------------
template <class Sink>
inline void lp_sp_lp(const Frame& f, Sink& sink) {  // L S L: t + v = phi
  if (f.m_rho + f.turn >= sink.best) return;
  const double t = fast_atan2(f.m_eta, f.m_xi);
  const double v = mod2pi(f.phi - t);
  sink.offer(std::abs(t) + f.m_rho + std::abs(v), kLSL, f.transform, t, f.m_rho, v);
}

template <class Sink>
inline void lp_sp_rp(const Frame& f, Sink& sink) {  // L S R: t - v = phi
  if (f.p_rho2 < 4.0) return;
  const double u = std::sqrt(f.p_rho2 - 4.0);
  if (u + f.turn >= sink.best) return;
  // t = angle(p) + atan2(2, u), as the angle of a complex product (one atan2 instead of two).
  const double t = fast_atan2(f.p_eta * u + 2.0 * f.p_xi, f.p_xi * u - 2.0 * f.p_eta);
  const double v = mod2pi(t - f.phi);
  sink.offer(std::abs(t) + u + std::abs(v), kLSR, f.transform, t, u, v);
}

// --- CCC (formula 8.3) ----------------------------------------------------------------------------
template <class Sink>
inline void lp_rm_l(const Frame& f, Sink& sink) {  // L R L: t - u + v = phi
  if (f.m_rho > 4.0) return;
  const double half_sin = 0.25 * f.m_rho;  // sin(-u/2)
  const double u = -2.0 * fast_asin(half_sin);
  if (-u + std::abs(mod2pi(f.phi + u)) >= sink.best) return;
  // t = angle(m) + u/2 + pi, as the angle of m * exp(i u/2) * (-1).
  const double c = std::sqrt(std::max(0.0, 1.0 - half_sin * half_sin)), s = -half_sin;
  const double t = fast_atan2(-(f.m_xi * s + f.m_eta * c), -(f.m_xi * c - f.m_eta * s));
  const double v = mod2pi(f.phi - t + u);
  sink.offer(std::abs(t) - u + std::abs(v), kLRL, f.transform, t, u, v);
}

// --- CCCC (formulas 8.7 and 8.8) ------------------------------------------------------------------
// The outer arcs (tau, omega) of a CCCC word given its middle arcs u, v, with the sines and cosines
// the callers know in closed form: (su, cu) of u, (sd, cd) of delta = u - v, and cv = cos(v).
inline void tau_omega(double u, double v, double su, double cu, double sd, double cd, double cv, double xi,
                      double eta, double phi, double& tau, double& omega) {
  const double a = su - sd;
  const double b = cu - cd - 1.0;
  const double t1 = fast_atan2(eta * a - xi * b, xi * a + eta * b);
  const double t2 = 2.0 * (cd - cv - cu) + 3.0;
  tau = t2 < 0 ? mod2pi(t1 + kPi) : t1;
  omega = mod2pi(tau - u + v - phi);
}

template <class Sink>
inline void lp_rup_lum_rm(const Frame& f, Sink& sink) {  // L R L R with arcs t, u, -u, v: t - 2u - v = phi
  const double rho = 0.25 * (2.0 + f.p_rho);
  if (rho > 1.0) return;
  const double u = fast_acos(rho);
  if (2.0 * u + std::abs(mod2pi(f.phi + 2.0 * u)) >= sink.best) return;
  // cos u = rho; delta = 2u; v = -u.
  const double su = std::sqrt(std::max(0.0, (1.0 - rho) * (1.0 + rho)));
  double t, v;
  tau_omega(u, -u, su, rho, 2.0 * su * rho, 2.0 * rho * rho - 1.0, rho, f.p_xi, f.p_eta, f.phi, t, v);
  sink.offer(std::abs(t) + 2.0 * u + std::abs(v), kLRLRa, f.transform, t, u, v);
}

template <class Sink>
inline void lp_rum_lum_rp(const Frame& f, Sink& sink) {  // L R L R with arcs t, u, u, v: t - v = phi
  const double rho = (20.0 - f.p_rho2) / 16.0;
  if (rho < 0.0 || rho > 1.0) return;
  const double u = -fast_acos(rho);
  if (-2.0 * u + f.turn >= sink.best) return;
  // cos u = rho, sin u = -sqrt(1 - rho^2) (u in [-pi, 0]); delta = 0; v = u.
  const double su = -std::sqrt(std::max(0.0, (1.0 - rho) * (1.0 + rho)));
  double t, v;
  tau_omega(u, u, su, rho, 0.0, 1.0, rho, f.p_xi, f.p_eta, f.phi, t, v);
  sink.offer(std::abs(t) - 2.0 * u + std::abs(v), kLRLRb, f.transform, t, u, v);
}

// --- CCSC (formulas 8.9 and 8.10; the second arc is a fixed quarter turn R-(pi/2)) ---------------
template <class Sink>
inline void lp_rm_sm_lm(const Frame& f, Sink& sink) {  // L R S L: t + pi/2 + v = phi
  if (f.m_rho2 < 4.0) return;
  const double r = std::sqrt(f.m_rho2 - 4.0);
  const double u = 2.0 - r;
  if (kHalfPi + std::abs(u) + f.turn_half >= sink.best) return;
  // t = angle(m) + atan2(r, -2), as the angle of m * (-2 + i r).
  const double t = fast_atan2(r * f.m_xi - 2.0 * f.m_eta, -2.0 * f.m_xi - r * f.m_eta);
  const double v = mod2pi(f.phi - kHalfPi - t);
  sink.offer(std::abs(t) + std::abs(u) + std::abs(v) + kHalfPi, kLRSL, f.transform, t, u, v);
}

template <class Sink>
inline void lp_rm_sm_rm(const Frame& f, Sink& sink) {  // L R S R: t + pi/2 - v = phi
  if (f.p_rho2 < 4.0) return;
  const double u = 2.0 - f.p_rho;
  if (kHalfPi + std::abs(u) + f.turn_half >= sink.best) return;
  const double t = fast_atan2(f.p_xi, -f.p_eta);  // angle of (-eta, xi): angle(p) + pi/2
  const double v = mod2pi(t + kHalfPi - f.phi);
  sink.offer(std::abs(t) + std::abs(u) + std::abs(v) + kHalfPi, kLRSR, f.transform, t, u, v);
}

// --- CCSCC (formula 8.11 as corrected in later literature; two fixed quarter turns) --------------
template <class Sink>
inline void lp_rm_slm_rp(const Frame& f, Sink& sink) {  // L R S L R: t - v = phi
  if (f.p_rho2 < 4.0) return;
  const double u = 4.0 - std::sqrt(f.p_rho2 - 4.0);
  if (kPi + std::abs(u) + f.turn >= sink.best) return;
  const double t = fast_atan2((4.0 - u) * f.p_xi - 2.0 * f.p_eta, -2.0 * f.p_xi + (u - 4.0) * f.p_eta);
  const double v = mod2pi(t - f.phi);
  sink.offer(std::abs(t) + std::abs(u) + std::abs(v) + kPi, kLRSLR, f.transform, t, u, v);
}

// All candidates for the unit-radius goal (x, y, phi), cheapest-first families so that the pruning
// bites early.
template <class Sink>
void solve(double x, double y, double phi, Sink& sink) {
  const double s = std::sin(phi), c = std::cos(phi);
  // sin(-phi) = -sin(phi), cos(-phi) = cos(phi).
  const Frame fwd[4] = {make_frame(x, y, phi, s, c, 0), make_frame(-x, y, -phi, -s, c, kTimeflip),
                        make_frame(x, -y, -phi, -s, c, kReflect),
                        make_frame(-x, -y, phi, s, c, kTimeflip | kReflect)};
  for (const Frame& f : fwd) lp_sp_lp(f, sink);
  for (const Frame& f : fwd) lp_sp_rp(f, sink);
  if (sink.best == -kInf) return;  // a sink with a floor has what it needs
  const double xb = x * c + y * s;
  const double yb = x * s - y * c;
  const Frame bwd[4] = {make_frame(xb, yb, phi, s, c, kBackwards),
                        make_frame(-xb, yb, -phi, -s, c, kBackwards | kTimeflip),
                        make_frame(xb, -yb, -phi, -s, c, kBackwards | kReflect),
                        make_frame(-xb, -yb, phi, s, c, kBackwards | kTimeflip | kReflect)};
  for (const Frame& f : fwd) lp_rm_l(f, sink);
  for (const Frame& f : bwd) lp_rm_l(f, sink);
  for (const Frame& f : fwd) lp_rup_lum_rm(f, sink);
  for (const Frame& f : fwd) lp_rum_lum_rp(f, sink);
  for (const Frame& f : fwd) lp_rm_sm_lm(f, sink);
  for (const Frame& f : fwd) lp_rm_sm_rm(f, sink);
  for (const Frame& f : bwd) lp_rm_sm_lm(f, sink);
  for (const Frame& f : bwd) lp_rm_sm_rm(f, sink);
  for (const Frame& f : fwd) lp_rm_slm_rp(f, sink);
}

// Wraps to [-pi, pi]: the cheap loop for the usual differences of two wrapped headings, fmod beyond.
inline double wrap_heading_change(double phi) { return std::abs(phi) <= 4 * kPi ? mod2pi(phi) : wrap_angle(phi); }

bool finite(double a, double b, double c) { return std::isfinite(a) && std::isfinite(b) && std::isfinite(c); }

}  // namespace

double reeds_shepp_length_unit_above(double x, double y, double phi, double floor) {
  if (!finite(x, y, phi)) return kInf;
  LengthSink sink;
  sink.floor = floor;
  solve(x, y, wrap_heading_change(phi), sink);
  return sink.result();
}

double reeds_shepp_length_unit(double x, double y, double phi) {
  return reeds_shepp_length_unit_above(x, y, phi, -kInf);
}

double reeds_shepp_length_above(double x0, double y0, double th0, double x1, double y1, double th1, double radius_m,
                                double floor_m) {
  const double dx = x1 - x0, dy = y1 - y0;
  const double c = std::cos(th0), s = std::sin(th0);
  const double inv_r = 1.0 / radius_m;
  // Goal in the start's frame, scaled to unit turning radius.
  return radius_m * reeds_shepp_length_unit_above((c * dx + s * dy) * inv_r, (-s * dx + c * dy) * inv_r, th1 - th0,
                                                  floor_m * inv_r);
}

double reeds_shepp_length(double x0, double y0, double th0, double x1, double y1, double th1, double radius_m) {
  return reeds_shepp_length_above(x0, y0, th0, x1, y1, th1, radius_m, -kInf);
}

namespace {

// The path of one candidate word (t, u, v of its base formula) for the original goal, in metres.
ReedsSheppPath word_path(Word word, uint8_t transform, double t, double u, double v, double radius_m) {
  ReedsSheppPath path;
  auto set = [&](std::initializer_list<char> types, std::initializer_list<double> lengths) {
    int i = 0;
    for (char ty : types) path.type[i++] = ty;
    i = 0;
    for (double l : lengths) path.segment_m[i++] = l;
    path.num_segments = i;
  };
  switch (word) {
    case kLSL: set({'L', 'S', 'L'}, {t, u, v}); break;
    case kLSR: set({'L', 'S', 'R'}, {t, u, v}); break;
    case kLRL: set({'L', 'R', 'L'}, {t, u, v}); break;
    case kLRLRa: set({'L', 'R', 'L', 'R'}, {t, u, -u, v}); break;
    case kLRLRb: set({'L', 'R', 'L', 'R'}, {t, u, u, v}); break;
    case kLRSL: set({'L', 'R', 'S', 'L'}, {t, -kHalfPi, u, v}); break;
    case kLRSR: set({'L', 'R', 'S', 'R'}, {t, -kHalfPi, u, v}); break;
    case kLRSLR: set({'L', 'R', 'S', 'L', 'R'}, {t, -kHalfPi, u, -kHalfPi, v}); break;
  }
  const int n = path.num_segments;
  if (transform & kTimeflip) {
    for (int i = 0; i < n; ++i) path.segment_m[i] = -path.segment_m[i];
  }
  if (transform & kReflect) {
    for (int i = 0; i < n; ++i) path.type[i] = path.type[i] == 'L' ? 'R' : (path.type[i] == 'R' ? 'L' : 'S');
  }
  if (transform & kBackwards) {
    std::reverse(path.type, path.type + n);
    std::reverse(path.segment_m, path.segment_m + n);
  }
  path.length_m = 0;
  for (int i = 0; i < n; ++i) {
    path.segment_m[i] *= radius_m;
    path.length_m += std::abs(path.segment_m[i]);
  }
  return path;
}

// The goal in the start's frame at unit radius, or false for non-finite input.
bool unit_goal(double x0, double y0, double th0, double x1, double y1, double th1, double radius_m, double& x, double& y,
               double& phi) {
  const double dx = x1 - x0, dy = y1 - y0;
  const double c = std::cos(th0), s = std::sin(th0);
  const double inv_r = 1.0 / radius_m;
  x = (c * dx + s * dy) * inv_r;
  y = (-s * dx + c * dy) * inv_r;
  phi = th1 - th0;
  if (!finite(x, y, phi)) return false;
  phi = wrap_heading_change(phi);
  return true;
}

}  // namespace

ReedsSheppPath reeds_shepp_path(double x0, double y0, double th0, double x1, double y1, double th1, double radius_m) {
  double x, y, phi;
  if (!unit_goal(x0, y0, th0, x1, y1, th1, radius_m, x, y, phi)) return {};
  PathSink sink;
  solve(x, y, phi, sink);
  return word_path(sink.word, sink.transform, sink.t, sink.u, sink.v, radius_m);
}

std::vector<ReedsSheppPath> reeds_shepp_paths(double x0, double y0, double th0, double x1, double y1, double th1,
                                              double radius_m) {
  double x, y, phi;
  if (!unit_goal(x0, y0, th0, x1, y1, th1, radius_m, x, y, phi)) return {};
  AllPathsSink sink;
  solve(x, y, phi, sink);
  std::vector<ReedsSheppPath> out;
  out.reserve(sink.candidates.size());
  for (const auto& c : sink.candidates) {
    ReedsSheppPath p = word_path(c.word, c.transform, c.t, c.u, c.v, radius_m);
    if (std::isfinite(p.length_m)) out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [](const ReedsSheppPath& a, const ReedsSheppPath& b) { return a.length_m < b.length_m; });
  return out;
}

// Sampling bound of the largest RS distance from the reference to a box pose g' = (a, c, h).
//
// Samples: the heading band is cut into slices of half-width dh around headings h_j; in each slice the
// position rectangle is covered by a grid of cells aligned with h_j (coordinates t along h_j, l across
// it), half-sizes dt and dl; g_i is a cell centre with heading h_j. Every box pose g' has a sample with
// |h - h_j| <= dh, |t - t_i| <= dt, |l - l_i| <= dl, and then, by the triangle inequality,
//   RS(ref, g') <= RS(ref, g_i) + RS(g', g_i),
// where a concrete path bounds the second term:
//   1. an arc of radius r turning by h_j - h: length <= r dh; it leaves the heading at h_j and moves
//      the position by at most r sin(dh) along h_j and r (1 - cos dh) across it;
//   2. a straight along h_j for the remaining along-offset: <= dt + r sin(dh);
//   3. a sideways shift by the remaining cross-offset delta <= dl + r (1 - cos dh) at constant
//      heading: L+ by alpha, R+ by alpha, straight back, with 2 r (1 - cos alpha) = delta, length
//      lat(delta) = 2 r alpha + 2 r sin(alpha).
// So max_i RS(ref, g_i) + r dh + dt + r sin(dh) + lat(dl + r (1 - cos dh)) is an upper bound. The
// sideways term grows like sqrt(dl): the lateral pitch is therefore much finer than the along pitch.
// A final 0.5 % covers rounding in the RS evaluations.
double reeds_shepp_box_bound(double along_m, double cross_m, double heading_rad, double radius_m, int max_samples) {
  const double r = radius_m;
  const double band = std::min(heading_rad, kPi);
  const int slices = band > 0 ? static_cast<int>(std::ceil(band / 0.02)) : 1;
  const double dh = band / slices;
  auto extents = [&](double h, double& t_ext, double& l_ext) {
    t_ext = along_m * std::abs(std::cos(h)) + cross_m * std::abs(std::sin(h));
    l_ext = along_m * std::abs(std::sin(h)) + cross_m * std::abs(std::cos(h));
  };
  auto heading_of = [&](int j) { return slices == 1 && band == 0 ? 0.0 : -band + (2 * j + 1) * dh; };
  // Target half-pitches relative to r, widened together until the sample count fits the budget.
  double dt_target = 0.05 * r, dl_target = 0.001 * r;
  for (int iter = 0; iter < 64; ++iter) {
    double count = 0;
    for (int j = 0; j < slices; ++j) {
      double te, le;
      extents(heading_of(j), te, le);
      count += std::max(1.0, std::ceil(te / dt_target)) * std::max(1.0, std::ceil(le / dl_target));
    }
    if (count <= max_samples) break;
    dt_target *= 1.2;
    dl_target *= 1.2;
  }
  double max_rs = 0, dt_max = 0, dl_max = 0;
  for (int j = 0; j < slices; ++j) {
    const double h = heading_of(j);
    const double ch = std::cos(h), sh = std::sin(h);
    double te, le;
    extents(h, te, le);
    const int nt = static_cast<int>(std::max(1.0, std::ceil(te / dt_target)));
    const int nl = static_cast<int>(std::max(1.0, std::ceil(le / dl_target)));
    const double dt = te / nt, dl = le / nl;
    dt_max = std::max(dt_max, dt);
    dl_max = std::max(dl_max, dl);
    const double reach = std::hypot(dt, dl);  // skip cells that cannot touch the rectangle
    for (int it = 0; it < nt; ++it) {
      const double t = -te + (2 * it + 1) * dt;
      for (int il = 0; il < nl; ++il) {
        const double l = -le + (2 * il + 1) * dl;
        const double a = t * ch - l * sh, c = t * sh + l * ch;
        if (std::abs(a) > along_m + reach || std::abs(c) > cross_m + reach) continue;
        max_rs = std::max(max_rs, r * reeds_shepp_length_unit(a / r, c / r, h));
      }
    }
  }
  const double sideways = dl_max + r * (1.0 - std::cos(dh));
  if (sideways > 2.0 * r) return kInf;  // far too coarse for the construction; no useful bound
  const double alpha = std::acos(1.0 - sideways / (2.0 * r));
  const double margin = r * dh + dt_max + r * std::sin(dh) + 2.0 * r * (alpha + std::sin(alpha));
  return (max_rs + margin) * 1.005;
}

}  // namespace bigha
