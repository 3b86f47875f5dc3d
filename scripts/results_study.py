"""Groups bigha-experiments result lines into problems and configurations, and computes the paper's
measures (results_measures.py) for every (system, near-meet mode, hysteresis, LCR) cell.

Runs are matched by their fields, not their names: kind, hysteresis, lcr_scale and near_meet. Forward
IGHA*, HA* and SST do not depend on the near-meet mode (near_meet "none"); backward IGHA* does (it joins
the exact start as Bi-IGHA* joins a near-meet), so each mode compares against its own backward run.
Files written before issue 17 label every line "exact" and have one mode.
"""
import collections
import json
import math
import sys

import results_measures as m

HYSTERESES = [(-1, "H=inf"), (250, "H=250")]
LCRS = [(1.0, "LCR"), (0.125, "LCR/8"), (0.015625, "LCR/64")]
MODES = ["paper", "exact"]
CONTROLS = {"kinematic_car": 10, "kinodynamic_car": 15, "hovercraft": 9, "point2d": 8}


def load(path):
    runs = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            try:
                runs.append(json.loads(line))
            except json.JSONDecodeError as e:
                sys.exit(f"{path}: line {n}: {e}")
    return [r for r in runs if r.get("status") != "skipped"]


def mode_of(run):
    return run.get("near_meet", "exact")


class Problem:
    def __init__(self, system, index):
        self.system, self.index, self.runs = system, index, []

    def find(self, kind, hysteresis=None, lcr_scale=None, mode=None):
        for r in self.runs:
            if r["kind"] != kind:
                continue
            if hysteresis is not None and r.get("hysteresis") != hysteresis:
                continue
            if lcr_scale is not None and not math.isclose(r.get("lcr_scale", 1.0), lcr_scale, rel_tol=1e-6):
                continue
            if mode is not None and mode_of(r) != mode:
                continue
            return r
        return None

    def feasible(self):
        return any(m.solved(r) for r in self.runs)

    def best_known(self):
        return min(r["best_cost"] for r in self.runs if m.solved(r))


class Study:
    def __init__(self, runs):
        self.runs = runs
        by_key, self.systems = {}, []
        for r in runs:
            key = (r["system"], r["problem"])
            by_key.setdefault(key, Problem(*key)).runs.append(r)
            if r["system"] not in self.systems:
                self.systems.append(r["system"])
        self.problems = sorted(by_key.values(), key=lambda p: (self.systems.index(p.system), p.index))
        self.modes = [mo for mo in MODES if any(r["kind"] == "bi" and mode_of(r) == mo for r in runs)]
        self.model = {r["system"]: r["model"] for r in runs}
        self._cells = {}

    def of(self, system):
        return [p for p in self.problems if p.system == system]

    def cell(self, system, mode, hysteresis, lcr_scale):
        """Per problem with all three runs and some path: the four Speedups and the branching factors."""
        key = (system, mode, hysteresis, lcr_scale)
        if key not in self._cells:
            out = []
            for p in self.of(system):
                fw = p.find("forward", hysteresis)
                bw = p.find("backward", hysteresis, mode=mode)
                bi = p.find("bi", hysteresis, lcr_scale, mode)
                if not (fw and bw and bi):
                    continue
                s = m.speedups(fw, bw, bi)
                if s is None:
                    continue
                out.append({"problem": p.index, "speedups": s, "factors": m.branching_factors(fw, bi)})
            self._cells[key] = out
        return self._cells[key]

    def summary(self, system, mode, hysteresis, lcr_scale):
        """Medians, p(Speedup > 1) with its Wilson interval and mu for one cell."""
        cs = self.cell(system, mode, hysteresis, lcr_scale)
        out = {"n": len(cs)}
        for which in ("first", "best"):
            for ref in ("for", "min"):
                vals = [c["speedups"][(which, ref)].value for c in cs]
                out[f"median_{which}_{ref}"] = median(vals)
                out[f"p_{which}_{ref}"] = m.wilson(sum(v > 1 for v in vals), len(vals))
            out[f"mu_{which}"] = m.mu([c["speedups"][(which, "min")] for c in cs])
        bstars = [c["factors"]["bstar"] for c in cs if not math.isnan(c["factors"]["bstar"])]
        out["bstar_median"] = median(bstars)
        out["bstar_above_1"] = (sum(b > 1 for b in bstars), len(bstars))
        return out

    def wall_s(self):
        return sum(r.get("wall_ms", 0) or 0 for r in self.runs) / 1000

    def provenance(self):
        return (sorted({r.get("commit", "?") for r in self.runs}), sorted({r.get("host", "?") for r in self.runs}))


def median(xs):
    xs = sorted(x for x in xs if not math.isnan(x))
    if not xs:
        return math.nan
    k = len(xs) // 2
    return xs[k] if len(xs) % 2 else 0.5 * (xs[k - 1] + xs[k])


def counts(study):
    return collections.Counter(p.system for p in study.problems), collections.Counter(
        p.system for p in study.problems if p.feasible())
