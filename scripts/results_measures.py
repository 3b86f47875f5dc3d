"""The Bi-IGHA* paper's measures, computed from bigha-experiments result lines (JSON objects).

Every definition below quotes the line of ../shared/paper/bi-igha.tex (section "Experiments" and
"Surprising Branching factors") that it implements. Where the paper leaves a case open (a run that found
no path, an odd path length), the choice is stated next to the code and in docs/RESULTS.md.

A result line's "solutions" holds one row per improving solution, in the order they were found:
[exp_f, exp_b, cost, level_f, level_b, elapsed_ms, source, executable, depth_f, depth_b,
depth_connection, vertices_f, vertices_b] (bench/experiments/run_one.hpp). Levels count from 0, the
coarsest resolution; a higher level is a finer one.
"""
import math

EXP_F, EXP_B, COST, LEVEL_F, LEVEL_B = 0, 1, 2, 3, 4
DEPTH_F, DEPTH_B, DEPTH_CONNECTION = 8, 9, 10
# "equivalent-or-better cost": costs are sums of floating-point edge costs, so equal costs found along
# different paths may differ in the last digits.
COST_REL_TOL = 1e-9


def solved(run):
    return bool(run and run.get("solved") and run.get("solutions"))


def expansions(sol):
    """Expansions of both directions when the solution was found (the paper counts them separately
    and a bidirectional run spends both)."""
    return sol[EXP_F] + sol[EXP_B]


def spent(run):
    """All expansions a run made: for a run without a solution the count it is censored at (its true
    n_first is larger, so a speedup against it is a lower bound)."""
    return run["exp_f"] + run["exp_b"]


def path_nodes(sol):
    """d: the number of nodes of the returned path, in search vertices: its Forward branch, its
    Backward branch and the connection's states between them (core/.../planned_path.hpp PathDepth)."""
    return sol[DEPTH_F] + sol[DEPTH_B] + sol[DEPTH_CONNECTION]


def solution_level(run, sol):
    """The level a solution was found at. Paper: "when a solution is found, either forward or backward
    search operates at a level (level_Bi-IGHA*) lower than IGHA*'s (level_IGHA*)", so Bi-IGHA*'s level
    is the lower (coarser) of its two directions' levels; a unidirectional run has one direction."""
    if run["kind"] == "backward":
        return sol[LEVEL_B]
    if run["kind"] == "bi":
        return min(sol[LEVEL_F], sol[LEVEL_B])
    return sol[LEVEL_F]


def at_most(cost, target):
    return cost <= target * (1 + COST_REL_TOL) + COST_REL_TOL


class Point:
    """Where a run stands for one measure: its expansion count n, the solution reached (None when the
    run never reached it: n is then the run's whole spend, a censored count)."""

    def __init__(self, run, sol):
        self.run, self.sol = run, sol
        self.n = expansions(sol) if sol is not None else spent(run)

    @property
    def reached(self):
        return self.sol is not None

    @property
    def level(self):
        return solution_level(self.run, self.sol) if self.sol is not None else None


def first_point(run):
    """Paper: "Let n_first(ALG) be the number of expansions required by an algorithm (either IGHA* or
    Bi-IGHA*) to obtain a solution." """
    return Point(run, run["solutions"][0] if solved(run) else None)


def best_point(run):
    """Paper: "n_best(IGHA*) [is] the number of expansions required by IGHA* to reach its best path cost
    within the expansion budget" (solution rows are improving, so the last one is the best)."""
    return Point(run, run["solutions"][-1] if solved(run) else None)


def reach_point(run, target):
    """Paper: "n_best(Bi-IGHA*) [is] the expansions required by Bi-IGHA* to reach an equivalent-or-better
    cost". Without a target (the IGHA* run found nothing) any solution is better: the first one."""
    if not solved(run):
        return Point(run, None)
    if target is None:
        return Point(run, run["solutions"][0])
    for sol in run["solutions"]:
        if at_most(sol[COST], target):
            return Point(run, sol)
    return Point(run, None)


def min_first(forward, backward):
    """Paper: "Since the first solution admits any cost, we compare Bi-IGHA* against the faster of
    forward/backward to the first (any) solution." A run that found nothing is slower than one that did."""
    a, b = first_point(forward), first_point(backward)
    return min((a, b), key=lambda p: (not p.reached, p.n))


def min_best(forward, backward):
    """Paper: "For the best solution, we compare the expansions taken by Bi-IGHA* with those of the
    forward/reverse IGHA* that achieves the lowest cost." Equal costs: the one that got there first."""
    a, b = best_point(forward), best_point(backward)
    inf = math.inf
    return min((a, b), key=lambda p: (p.sol[COST] if p.reached else inf, p.n))


class Speedup:
    """One Speedup := n(IGHA*) / n(Bi-IGHA*), with both points kept for the level comparison. None of
    the measures is defined when neither IGHA* nor Bi-IGHA* found a path (the caller skips it)."""

    def __init__(self, ref, bi):
        self.ref, self.bi = ref, bi
        self.value = ref.n / bi.n if bi.n > 0 else math.inf
        # A count that never reached its solution is censored: the ratio is then a bound, not a value.
        self.censored = not (ref.reached and bi.reached)

    @property
    def levels_known(self):
        return self.ref.reached and self.bi.reached


def speedups(forward, backward, bi):
    """The four Speedups of one problem and configuration, keyed (first|best, for|min); None when no
    run of the three found a path."""
    if not (solved(forward) or solved(backward) or solved(bi)):
        return None
    out = {}
    # Paper: "Speedup := n_first(IGHA*)/n_first(Bi-IGHA*)"; For. is forward IGHA*, Min. the faster one.
    out[("first", "for")] = Speedup(first_point(forward), first_point(bi))
    out[("first", "min")] = Speedup(min_first(forward, backward), first_point(bi))
    # Paper: "the Speedup := n_best(IGHA*)/n_best(Bi-IGHA*)", Bi-IGHA* measured to reach the reference's cost.
    for key, ref in (("for", best_point(forward)), ("min", min_best(forward, backward))):
        target = ref.sol[COST] if ref.reached else None
        out[("best", key)] = Speedup(ref, reach_point(bi, target))
    return out


def mu(speedup_list):
    """Paper: "mu_<= := p(level_Bi-IGHA* <= level_IGHA* | Speedup > 1) and mu_< := p(level_Bi-IGHA* <
    level_IGHA* | Speedup > 1)", against Min. ("We make the above comparisons against the best of forward
    and reverse IGHA*"). The levels are those of the two solutions the Speedup compares; problems where
    either run never reached its solution have no level to compare and are left out. Returns
    (mu_leq, mu_lt, n)."""
    sel = [s for s in speedup_list if s is not None and s.value > 1 and s.levels_known]
    if not sel:
        return (math.nan, math.nan, 0)
    leq = sum(s.bi.level <= s.ref.level for s in sel)
    lt = sum(s.bi.level < s.ref.level for s in sel)
    return (leq / len(sel), lt / len(sel), len(sel))


def geometric_sum(b, terms):
    """sum_{n=0}^{terms-1} b^n (inf when it overflows)."""
    if terms <= 0:
        return 0.0
    if abs(b - 1.0) < 1e-12:
        return float(terms)
    try:
        return (b ** terms - 1.0) / (b - 1.0)
    except OverflowError:
        return math.inf


def solve_branching(e, d):
    """b with E = sum_{n=0}^{d-1} b^n (bisection; the sum grows with b >= 0 and is 1 at b = 0). NaN when
    no b exists: E < 1, or d < 2 (the sum is then 1 whatever b)."""
    if d < 2 or not e >= 1:
        return math.nan
    lo, hi = 0.0, max(1.0, float(e))  # sum(hi) >= 1 + hi > e
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if geometric_sum(mid, d) > e:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def ideal_expansions(b_uni, d_uni):
    """Paper: "E^ideal_bi := 2 sum_{n=0}^{n=d_uni/2-1} (b_uni)^n". The sum runs over whole n, so for an odd
    d_uni its upper limit d_uni/2 - 1 is rounded down (n = 0 .. floor(d_uni/2) - 1)."""
    return 2.0 * geometric_sum(b_uni, d_uni // 2)


def branching_factors(uni, bi):
    """b_uni, b_ideal, b_bi and B* for the best-cost paths of a unidirectional and a bidirectional run
    (paper Fig. "B* ... for the best cost path"). NaNs when either found nothing.
    Paper: "Let E_uni be the number of node expansions and d_uni be the number of nodes of the path
    returned. Then, b_uni is the solution to the following equation: E_uni = sum_{n=0}^{n=d_uni-1}
    (b_uni)^n"; "E^ideal_bi = sum_{n=0}^{n=d_uni-1} (b^ideal_bi)^n"; "E_bi = sum_{n=0}^{n=d_bi-1}
    (b_bi)^n"; "B* = b^ideal_bi / b_bi". E is the expansions when the best-cost path was found."""
    nan = {"b_uni": math.nan, "b_ideal": math.nan, "b_bi": math.nan, "bstar": math.nan, "e_uni": math.nan}
    if not (solved(uni) and solved(bi)):
        return nan
    su, sb = uni["solutions"][-1], bi["solutions"][-1]
    d_uni, d_bi = path_nodes(su), path_nodes(sb)
    b_uni = solve_branching(expansions(su), d_uni)
    b_bi = solve_branching(expansions(sb), d_bi)
    b_ideal = solve_branching(ideal_expansions(b_uni, d_uni), d_uni) if not math.isnan(b_uni) else math.nan
    bstar = b_ideal / b_bi if b_bi > 0 else math.nan
    return {"b_uni": b_uni, "b_ideal": b_ideal, "b_bi": b_bi, "bstar": bstar, "e_uni": expansions(su)}


def wilson(k, n, z=1.96):
    """Share k/n with its 95% Wilson score interval: (p, low, high)."""
    if n == 0:
        return (math.nan, math.nan, math.nan)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (p, max(0.0, c - h), min(1.0, c + h))
