#!/usr/bin/python3
"""Turns bigha-experiments results (JSON Lines) into the Bi-IGHA* paper's figures, its H1-H5 table and
the per-cell tables behind it, with the paper's own definitions (scripts/results_measures.py, each
quoting the line of ../shared/paper/bi-igha.tex it implements).

    scripts/plot_results.py RESULTS.jsonl [--out DIR] [--tables FILE]
                            [--closed-loop LABEL=missions.jsonl ...] [--require-all]

Writes DIR/fig6_speedup_MODE.png, fig7_p_speedup_MODE.png, fig8_mu_MODE.png, fig9_success_cost_MODE.png,
bstar_MODE.png for each near-meet mode in the file, closed_loop.png when --closed-loop is given, and the
tables (markdown, default DIR/tables.md). --require-all fails unless every figure was written and the table
has a row for each of H1-H5 (the CI smoke test). Uses Debian's python3-matplotlib and python3-numpy (hence
/usr/bin/python3).
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results_figures as figures  # noqa: E402
from results_study import HYSTERESES, LCRS, Study, counts, load  # noqa: E402


def fmt(x, nd=2):
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{nd}f}"


def fmt_p(p):
    return "n/a" if math.isnan(p[0]) else f"{p[0]:.2f} [{p[1]:.2f}, {p[2]:.2f}]"


def cells(study, mode):
    for system in study.systems:
        for h, h_label in HYSTERESES:
            for scale, lcr_label in LCRS:
                s = study.summary(system, mode, h, scale)
                if s["n"]:
                    yield system, h_label, lcr_label, s


def cell_table(study, mode):
    rows = [f"#### near-meet mode {mode}", "",
            "| system | H | LCR | n | median S first For. / Min. | median S best For. / Min. | p(S first>1) For. | "
            "p(S first>1) Min. | p(S best>1) For. | p(S best>1) Min. | mu_<= / mu_< first (n) | mu_<= / mu_< best (n) | "
            "median B* | B* > 1 |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for system, hl, ll, s in cells(study, mode):
        mf, mb = s["mu_first"], s["mu_best"]
        k, n = s["bstar_above_1"]
        rows.append(f"| {system} | {hl} | {ll} | {s['n']} | {fmt(s['median_first_for'])} / {fmt(s['median_first_min'])} | "
                    f"{fmt(s['median_best_for'])} / {fmt(s['median_best_min'])} | {fmt_p(s['p_first_for'])} | "
                    f"{fmt_p(s['p_first_min'])} | {fmt_p(s['p_best_for'])} | {fmt_p(s['p_best_min'])} | "
                    f"{fmt(mf[0])} / {fmt(mf[1])} ({mf[2]}) | {fmt(mb[0])} / {fmt(mb[1])} ({mb[2]}) | "
                    f"{fmt(s['bstar_median'])} | {k}/{n} |")
    return "\n".join(rows)


def verdict(good, total):
    if total == 0:
        return "no data"
    return "holds" if good == total else "fails" if good == 0 else "partly"


def hypotheses_by_mode(study, mode):
    """Our figure and verdict for H1-H4 and B* in one mode: counted over the (system, H, LCR) cells."""
    cs = list(cells(study, mode))
    out = {}
    # H1 "A variant of Bi-IGHA* achieves Speedup>1": per system, the best variant's median Speedup (Min.).
    per_system = []
    good = 0
    for system in study.systems:
        mine = [s for sy, _, _, s in cs if sy == system]
        if not mine:
            continue
        bf = max((s["median_first_min"] for s in mine), default=math.nan)
        bb = max((s["median_best_min"] for s in mine), default=math.nan)
        good += bf > 1 and bb > 1
        per_system.append(f"{system} {fmt(bf)} / {fmt(bb)}")
    out["H1"] = ("best variant's median Speedup first / best (Min.): " + "; ".join(per_system),
                 verdict(good, len(per_system)))
    # H2 "p(Speedup>1)>0.5": cells where it holds, first and best, For. and Min.
    parts, good, total = [], 0, 0
    for which in ("first", "best"):
        for ref, rl in (("for", "For."), ("min", "Min.")):
            k = sum(s[f"p_{which}_{ref}"][0] > 0.5 for *_, s in cs)
            parts.append(f"{which} {rl} {k}/{len(cs)}")
            good, total = good + k, total + len(cs)
    out["H2"] = ("cells (system x H x LCR) with p(S>1) > 0.5: " + ", ".join(parts), verdict(good, total))
    # H3 / H4: mu against Min. over the cells that have a problem with Speedup > 1.
    for h, idx, name in (("H3", 0, "mu_<="), ("H4", 1, "mu_<")):
        parts, good, total = [], 0, 0
        for which in ("first", "best"):
            have = [s for *_, s in cs if s[f"mu_{which}"][2] > 0]
            k = sum(s[f"mu_{which}"][idx] > 0.5 for s in have)
            vals = [s[f"mu_{which}"][idx] for s in have]
            rng = f" (range {fmt(min(vals))}-{fmt(max(vals))})" if vals else ""
            parts.append(f"{which} {k}/{len(have)}{rng}")
            good, total = good + k, total + len(have)
        out[h] = (f"cells with {name} > 0.5 (Min.): " + ", ".join(parts), verdict(good, total))
    k = sum(s["bstar_above_1"][0] for *_, s in cs)
    n = sum(s["bstar_above_1"][1] for *_, s in cs)
    out["B*"] = (f"problems with B* > 1 (all cells): {k}/{n}", "holds" if k > 0 else ("fails" if n else "no data"))
    return out


def closed_loop_figures(missions):
    """H5 per closed-loop file: success of Bi-IGHA* and IGHA* at each budget, and the paper's comparison
    (Bi-IGHA* at the smallest budget against IGHA* at the largest)."""
    rate = {}
    for r in missions:
        k = (r["planner"], r["expansions_per_plan"])
        s, n = rate.get(k, (0, 0))
        rate[k] = (s + bool(r["success"]), n + 1)
    budgets = sorted({b for _, b in rate}, reverse=True)
    text = ", ".join(f"{b}: Bi {rate.get(('Bi-IGHA*', b), (0, 0))[0]}/{rate.get(('Bi-IGHA*', b), (0, 0))[1]} vs "
                     f"IGHA* {rate.get(('IGHA*', b), (0, 0))[0]}/{rate.get(('IGHA*', b), (0, 0))[1]}" for b in budgets)
    wins = sum(rate.get(("Bi-IGHA*", b), (0, 1))[0] / max(1, rate.get(("Bi-IGHA*", b), (0, 1))[1]) >
               rate.get(("IGHA*", b), (0, 1))[0] / max(1, rate.get(("IGHA*", b), (0, 1))[1]) for b in budgets)
    return f"missions succeeded per budget {text}", verdict(wins, len(budgets))


CLAIMS = {
    "H1": "A variant of Bi-IGHA* achieves Speedup > 1",
    "H2": "p(Speedup > 1) > 0.5 (always for the first path, often for the best)",
    "H3": "mu_<= > 0.5 (always)",
    "H4": "mu_< > 0.5 (always)",
    "H5": "Bi-IGHA* achieves higher success rates than IGHA* for a given expansion budget (closed loop)",
    "B*": "instances with B* > 1 exist",
}


def hypotheses_table(study, closed_loop):
    by_mode = {mode: hypotheses_by_mode(study, mode) for mode in study.modes}
    for mode, missions in closed_loop.items():
        by_mode.setdefault(mode, {})["H5"] = closed_loop_figures(missions)
    rows = ["| claim | paper | paper mode | verdict | exact mode | verdict |", "|---|---|---|---|---|---|"]
    for h, claim in CLAIMS.items():
        cols = []
        for mode in ("paper", "exact"):
            fig, v = by_mode.get(mode, {}).get(h, ("not run", "no data"))
            cols += [fig, v]
        rows.append(f"| {h} | {claim} | {cols[0]} | {cols[1]} | {cols[2]} | {cols[3]} |")
    return "\n".join(rows)


def success_table(study):
    rows = ["| system | planner | mode | feasible | solved | median expansions to first | mean best cost / best known |",
            "|---|---|---|---|---|---|---|"]
    for system in study.systems:
        feas = [p for p in study.of(system) if p.feasible()]
        names = []  # (planner, mode, kind) in the order the file has them
        for p in feas:
            for r in p.runs:
                key = (r["planner"], r.get("near_meet", "exact"), r["kind"])
                if key not in names:
                    names.append(key)
        for name, mode, kind in names:
            rs = [(p, next((r for r in p.runs if r["planner"] == name), None)) for p in feas]
            rs = [(p, r) for p, r in rs if r]
            ok = [(p, r) for p, r in rs if r.get("solved")]
            firsts = sorted(r["solutions"][0][0] + r["solutions"][0][1] for _, r in ok) if kind != "sst" else []
            ratio = [r["best_cost"] / p.best_known() for p, r in ok]
            rows.append(f"| {system} | {name} | {mode} | {len(rs)} | {len(ok)} | "
                        f"{fmt(firsts[len(firsts) // 2], 0) if firsts else 'n/a'} | "
                        f"{fmt(sum(ratio) / len(ratio), 3) if ratio else 'n/a'} |")
    return "\n".join(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results")
    ap.add_argument("--out", default="docs/figures")
    ap.add_argument("--tables", default=None, help="markdown tables file (default OUT/tables.md)")
    ap.add_argument("--closed-loop", action="append", default=[], metavar="MODE=FILE",
                    help="a bigha-closed-loop missions.jsonl, labelled by its near-meet mode (paper or exact)")
    ap.add_argument("--require-all", action="store_true", help="fail unless every figure and H1-H5 row is there")
    args = ap.parse_args()
    study = Study(load(args.results))
    closed = {}
    for spec in args.closed_loop:
        label, _, path = spec.partition("=")
        if not path:
            sys.exit(f"--closed-loop {spec}: expected MODE=FILE")
        with open(path) as f:
            closed[label] = [json.loads(line) for line in f if line.strip()]
    os.makedirs(args.out, exist_ok=True)
    written = []
    for mode in study.modes:
        for fig in (figures.fig6_speedup, figures.fig7_p_speedup, figures.fig8_mu, figures.fig9_success_cost,
                    figures.fig_bstar):
            written.append(fig(study, mode, args.out))
    if closed:
        written.append(figures.fig_closed_loop(closed, args.out))
    n, feasible = counts(study)
    commits, hosts = study.provenance()
    table = hypotheses_table(study, closed)
    text = ["## Problems", "", "| system | problems run | feasible (some planner solved it) |", "|---|---|---|"]
    text += [f"| {s} | {n[s]} | {feasible[s]} |" for s in study.systems]
    text += ["", f"{len(study.runs)} runs; sum of per-run planning time {study.wall_s():.0f} s; commits {commits}; "
             f"machines {hosts}.", "", "## H1-H5", "", table, "", "## Per cell", ""]
    text += [cell_table(study, mode) + "\n" for mode in study.modes]
    text += ["## Success and cost per planner", "", success_table(study), ""]
    tables = args.tables or os.path.join(args.out, "tables.md")
    with open(tables, "w") as f:
        f.write("\n".join(text))
    print(f"wrote {len(written)} figures to {args.out} and tables to {tables}")
    if args.require_all:
        missing = [p for p in written if not os.path.getsize(p)]
        need = 5 * 2 + (1 if closed else 0)
        rows = [h for h in ("H1", "H2", "H3", "H4", "H5") if f"| {h} |" not in table]
        if len(study.modes) < 2 or len(written) < need or missing or rows:
            sys.exit(f"incomplete: modes {study.modes}, {len(written)}/{need} figures, empty {missing}, rows missing {rows}")


if __name__ == "__main__":
    main()
