#!/usr/bin/python3
"""Unit tests of scripts/results_measures.py on hand-computed cases (ctest: results_measures)."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results_measures as m  # noqa: E402


def sol(exp_f, exp_b, cost, level_f=0, level_b=0, depth=(0, 0, 0)):
    """A solution row as bigha-experiments writes it."""
    return [exp_f, exp_b, cost, level_f, level_b, 1.0, 0, 1, depth[0], depth[1], depth[2], 0, 0]


def run(kind, solutions, exp_f, exp_b=0):
    return {"kind": kind, "solved": bool(solutions), "solutions": solutions, "exp_f": exp_f, "exp_b": exp_b}


class BranchingFactor(unittest.TestCase):
    def test_five_nodes_and_31_expansions_give_2(self):
        # 1 + 2 + 4 + 8 + 16 = 31
        self.assertAlmostEqual(m.solve_branching(31, 5), 2.0, places=9)

    def test_depth_below_two_has_no_factor(self):
        self.assertTrue(math.isnan(m.solve_branching(31, 1)))
        self.assertTrue(math.isnan(m.solve_branching(0.5, 4)))

    def test_ideal_expansions_are_two_half_depth_trees(self):
        # d_uni = 6, b_uni = 2: 2 (1 + 2 + 4) = 14; odd d_uni = 5 rounds d/2 - 1 down: 2 (1 + 2) = 6.
        self.assertAlmostEqual(m.ideal_expansions(2.0, 6), 14.0)
        self.assertAlmostEqual(m.ideal_expansions(2.0, 5), 6.0)

    def test_bstar_case(self):
        # Forward IGHA*'s best path: 4 nodes at 7240 expansions = 1 + 19 + 361 + 6859, so b_uni = 19;
        # E_ideal = 2 (1 + 19) = 40 = 1 + 3 + 9 + 27, so b_ideal = 3. Bi-IGHA*'s best path: 5 nodes (3
        # Forward, 1 Backward, 1 connection) at 20 + 11 = 31 expansions, so b_bi = 2 and B* = 3 / 2.
        # Earlier (worse) solutions must not count: each run has one before its best.
        fw = run("forward", [sol(100, 0, 50.0, depth=(9, 0, 0)), sol(7240, 0, 40.0, depth=(4, 0, 0))], 50000)
        bi = run("bi", [sol(5, 5, 60.0, depth=(2, 2, 0)), sol(20, 11, 39.0, depth=(3, 1, 1))], 50000, 50000)
        f = m.branching_factors(fw, bi)
        self.assertAlmostEqual(f["b_uni"], 19.0, places=6)
        self.assertAlmostEqual(f["b_ideal"], 3.0, places=6)
        self.assertAlmostEqual(f["b_bi"], 2.0, places=6)
        self.assertAlmostEqual(f["bstar"], 1.5, places=6)

    def test_bstar_needs_both_paths(self):
        fw = run("forward", [], 50000)
        bi = run("bi", [sol(20, 11, 39.0, depth=(3, 1, 1))], 50000, 50000)
        self.assertTrue(math.isnan(m.branching_factors(fw, bi)["bstar"]))


class SpeedupAgainstMin(unittest.TestCase):
    def setUp(self):
        # Forward: first at 200 (cost 12), best 10 at 1000. Backward: first at 100 (cost 11), best 9 at
        # 3000 (slower but cheaper). Bi-IGHA*: first at 50, <= 10 at 300, <= 9 at 500.
        self.fw = run("forward", [sol(200, 0, 12.0, 2), sol(1000, 0, 10.0, 3)], 50000)
        self.bw = run("backward", [sol(0, 100, 11.0, 0, 1), sol(0, 3000, 9.0, 0, 4)], 0, 50000)
        self.bi = run("bi", [sol(25, 25, 15.0, 1, 2), sol(150, 150, 10.0, 2, 3), sol(250, 250, 9.0, 3, 1)], 50000, 50000)
        self.s = m.speedups(self.fw, self.bw, self.bi)

    def test_first_min_is_the_faster_direction(self):
        self.assertAlmostEqual(self.s[("first", "for")].value, 200 / 50)
        self.assertAlmostEqual(self.s[("first", "min")].value, 100 / 50)

    def test_best_min_is_the_direction_with_the_lower_cost(self):
        # Min. = backward (cost 9 < 10) although it took longer: 3000 / 500.
        self.assertAlmostEqual(self.s[("best", "min")].value, 3000 / 500)
        # For. = forward's best 10 at 1000; Bi-IGHA* reaches <= 10 at 300.
        self.assertAlmostEqual(self.s[("best", "for")].value, 1000 / 300)
        self.assertFalse(self.s[("best", "min")].censored)

    def test_bi_never_reaching_the_cost_is_censored_at_its_spend(self):
        bi = run("bi", [sol(25, 25, 15.0)], 40000, 40000)
        s = m.speedups(self.fw, self.bw, bi)[("best", "min")]
        self.assertAlmostEqual(s.value, 3000 / 80000)
        self.assertTrue(s.censored)

    def test_unsolved_igha_counts_its_spend_and_bi_its_first_solution(self):
        fw, bw = run("forward", [], 50000), run("backward", [], 0, 50000)
        s = m.speedups(fw, bw, self.bi)
        self.assertAlmostEqual(s[("best", "min")].value, 50000 / 50)
        self.assertTrue(s[("best", "min")].censored)

    def test_no_path_anywhere_is_no_comparison(self):
        self.assertIsNone(m.speedups(run("forward", [], 9), run("backward", [], 0, 9), run("bi", [], 9, 9)))


class Mu(unittest.TestCase):
    def test_coarser_direction_counts_and_min_is_the_reference(self):
        # Problem A: Bi-IGHA* first at levels (forward 4, backward 1): its level is 1, the coarser.
        # Min. is backward (first at 100, level 2) -> 1 < 2. Speedup 100 / 50 > 1.
        fw = run("forward", [sol(200, 0, 12.0, 3)], 50000)
        bw = run("backward", [sol(0, 100, 11.0, 0, 2)], 0, 50000)
        a = m.speedups(fw, bw, run("bi", [sol(25, 25, 15.0, 4, 1)], 50000, 50000))[("first", "min")]
        self.assertEqual(a.bi.level, 1)
        self.assertEqual(a.ref.level, 2)
        # Problem B: levels equal (2 and 2): counts for mu_leq, not mu_lt. Speedup 100 / 40.
        b = m.speedups(fw, bw, run("bi", [sol(20, 20, 15.0, 2, 3)], 50000, 50000))[("first", "min")]
        # Problem C: Speedup 100 / 400 < 1: not counted even though its level (0) is lower.
        c = m.speedups(fw, bw, run("bi", [sol(200, 200, 15.0, 0, 0)], 50000, 50000))[("first", "min")]
        # Problem D: Speedup > 1 only because forward and backward found nothing: no level to compare.
        d = m.speedups(run("forward", [], 50000), run("backward", [], 0, 50000),
                       run("bi", [sol(20, 20, 15.0, 0, 0)], 50000, 50000))[("first", "min")]
        self.assertEqual(m.mu([a, b, c, d, None]), (1.0, 0.5, 2))

    def test_no_speedup_gives_nan(self):
        leq, lt, n = m.mu([])
        self.assertTrue(math.isnan(leq) and math.isnan(lt) and n == 0)


class Wilson(unittest.TestCase):
    def test_known_interval(self):
        # 8 of 10 at z = 1.96: 0.4902 .. 0.9433 (Wilson score interval).
        p, lo, hi = m.wilson(8, 10)
        self.assertAlmostEqual(p, 0.8)
        self.assertAlmostEqual(lo, 0.4902, places=3)
        self.assertAlmostEqual(hi, 0.9433, places=3)


if __name__ == "__main__":
    unittest.main()
