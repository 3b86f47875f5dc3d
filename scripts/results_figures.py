"""The paper's figures from a results_study.Study, one file per near-meet mode:
fig6_speedup_MODE.png (Speedup distributions, For./Min. x first/best x LCR), fig7_p_speedup_MODE.png
(p(Speedup > 1) with 95% Wilson intervals across LCRs), fig8_mu_MODE.png (mu bars against Min.),
fig9_success_cost_MODE.png (success and cost against expansions, SST as reference), bstar_MODE.png (B*
against forward expansions, best-cost paths) and closed_loop.png (H5: missions completed against time).
"""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import results_measures as m  # noqa: E402
from results_study import CONTROLS, HYSTERESES, LCRS  # noqa: E402

# The paper's colours: red for the first solution, blue for the best; lighter for smaller LCRs.
FIRST = ["#ac1016", "#d9544f", "#f2a09c"]
BEST = ["#0c57a0", "#4f8fcf", "#9cc3ea"]
BI_GREEN = ["#2f7a27", "#6fb863", "#a6dba0"]
IGHA_PURPLE = "#7b5a8c"


def _save(fig, out, name):
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def fig6_speedup(study, mode, out):
    """Survival curves P(Speedup >= x) per LCR and hysteresis; 95% Wilson bands where n > 30 (paper:
    "Confidence intervals are shown only for n>30")."""
    systems = study.systems
    fig, axes = plt.subplots(2, 2 * len(systems), figsize=(3.2 * 2 * len(systems), 6), squeeze=False)
    grid = np.logspace(-3, 3, 121)
    for si, system in enumerate(systems):
        for ri, (ref, ref_label) in enumerate((("for", "For."), ("min", "Min"))):
            for wi, (which, colours) in enumerate((("first", FIRST), ("best", BEST))):
                ax = axes[ri][2 * si + wi]
                for h, h_label in HYSTERESES:
                    for li, (scale, lcr_label) in enumerate(LCRS):
                        vals = np.array([c["speedups"][(which, ref)].value for c in study.cell(system, mode, h, scale)])
                        if len(vals) == 0:
                            continue
                        k = np.array([(vals >= x).sum() for x in grid])
                        ax.plot(grid, k / len(vals), "-" if h < 0 else "--", color=colours[li], lw=1.2,
                                label=f"{lcr_label} {h_label}")
                        if len(vals) > 30:
                            band = np.array([m.wilson(int(kk), len(vals))[1:] for kk in k])
                            ax.fill_between(grid, band[:, 0], band[:, 1], color=colours[li], alpha=0.12, lw=0)
                ax.axvline(1.0, color="grey", lw=0.8, ls=":")
                ax.set_xscale("log")
                ax.set_ylim(0, 1.02)
                ax.set_title(f"{system} {ref_label}, {which.capitalize()}", fontsize=9)
                ax.set_xlabel("Speedup", fontsize=8)
                if 2 * si + wi == 0:
                    ax.set_ylabel("share of problems with Speedup >= x", fontsize=8)
                ax.tick_params(labelsize=7)
    axes[0][0].legend(fontsize=6)
    fig.suptitle(f"Speedup distributions, near-meet mode {mode}", fontsize=10)
    return _save(fig, out, f"fig6_speedup_{mode}.png")


def fig7_p_speedup(study, mode, out):
    systems = study.systems
    fig, axes = plt.subplots(1, len(systems), figsize=(4.5 * len(systems), 3.4), squeeze=False)
    bars = [("for", "first"), ("for", "best"), ("min", "first"), ("min", "best")]
    width = 0.8 / (len(bars) * len(HYSTERESES))
    for si, system in enumerate(systems):
        ax = axes[0][si]
        for li, (scale, lcr_label) in enumerate(LCRS):
            k = 0
            for ref, which in bars:
                for h, h_label in HYSTERESES:
                    s = study.summary(system, mode, h, scale)
                    p, lo, hi = s[f"p_{which}_{ref}"]
                    colour = (FIRST if which == "first" else BEST)[0 if h < 0 else 1]
                    x = li + (k - len(bars) * len(HYSTERESES) / 2 + 0.5) * width
                    if not math.isnan(p):
                        ax.bar(x, p, width, yerr=[[max(0.0, p - lo)], [max(0.0, hi - p)]], capsize=1.5, color=colour,
                               hatch="" if ref == "for" else "//", edgecolor="white", lw=0)
                    k += 1
        ax.axhline(0.5, color="grey", lw=0.8, ls="--")
        ax.set_xticks(range(len(LCRS)))
        ax.set_xticklabels([label for _, label in LCRS])
        ax.set_ylim(0, 1)
        ax.set_title(f"{system}: p(Speedup > 1), 95% CI (n = {study.summary(system, mode, -1, 1.0)['n']})", fontsize=9)
    fig.suptitle(f"near-meet mode {mode}. Per LCR: For. (plain) then Min (hatched); red first, blue best; "
                 "dark H=inf, light H=250", fontsize=9)
    return _save(fig, out, f"fig7_p_speedup_{mode}.png")


def fig8_mu(study, mode, out):
    fig, ax = plt.subplots(figsize=(12, 3.6))
    labels, series = [], {("first", 0): [], ("first", 1): [], ("best", 0): [], ("best", 1): []}
    for system in study.systems:
        for h, h_label in HYSTERESES:
            for scale, lcr_label in LCRS:
                s = study.summary(system, mode, h, scale)
                labels.append(f"{system}\n{h_label}\n{lcr_label}")
                for which in ("first", "best"):
                    leq, lt, n = s[f"mu_{which}"]
                    series[(which, 0)].append(leq)
                    series[(which, 1)].append(lt)
    x = np.arange(len(labels))
    for i, ((which, strict), vals) in enumerate(series.items()):
        colour = (FIRST if which == "first" else BEST)[strict]
        ax.bar(x + (i - 1.5) * 0.2, vals, 0.2, color=colour, label=f"{'mu_<' if strict else 'mu_<='} {which}")
    ax.axhline(0.5, color="grey", lw=0.8, ls="--")
    ax.set_xticks(x)
    ax.set_xticklabels(labels, fontsize=6)
    ax.set_ylim(0, 1)
    ax.set_title(f"mu against Min. (problems with Speedup > 1), near-meet mode {mode}", fontsize=9)
    ax.legend(fontsize=7, ncol=4)
    return _save(fig, out, f"fig8_mu_{mode}.png")


def _curves(problems, run_of, xs, x_of):
    """Success share at each x over the feasible problems, and the mean cost / best known at each x
    over a fixed set. Paper: "Mean cost is computed for problems succeeding in the first 50 %": the
    first half of the feasible problems to get a solution (fewer if the planner solved fewer), from
    the x where all of them have one."""
    firsts = []
    for p in problems:
        r = run_of(p)
        if m.solved(r):
            firsts.append((x_of(r, r["solutions"][0]), p, r))
    firsts.sort(key=lambda t: t[0])
    half = firsts[:max(1, math.ceil(0.5 * len(problems)))] if firsts else []
    succ, cost = [], []
    for x in xs:
        succ.append(sum(f <= x for f, _, _ in firsts) / len(problems))
        if half and half[-1][0] <= x:
            ratios = [[s for s in r["solutions"] if x_of(r, s) <= x][-1][m.COST] / p.best_known() for _, p, r in half]
            cost.append(np.mean(ratios))
        else:
            cost.append(np.nan)
    return succ, cost


def fig9_success_cost(study, mode, out):
    systems = study.systems
    fig, axes = plt.subplots(1, 2 * len(systems), figsize=(3.2 * 2 * len(systems), 3.2), squeeze=False)
    xs = np.unique(np.logspace(1, 5, 50).astype(int))
    for si, system in enumerate(systems):
        feas = [p for p in study.of(system) if p.feasible()]
        if not feas:
            continue
        lines = [(f"Bi-IGHA* {lcr_label}", BI_GREEN[li], lambda p, s=scale: p.find("bi", -1, s, mode), "-")
                 for li, (scale, lcr_label) in enumerate(LCRS)]
        lines.append(("IGHA* forward", IGHA_PURPLE, lambda p: p.find("forward", -1), "-"))
        lines.append(("IGHA* backward", IGHA_PURPLE, lambda p: p.find("backward", -1, mode=mode), "--"))
        controls = CONTROLS.get(study.model[system], 1)
        for label, colour, run_of, ls in lines:
            succ, cost = _curves(feas, run_of, xs, lambda r, s: m.expansions(s))
            axes[0][2 * si].plot(xs, succ, ls, color=colour, label=label, lw=1.2)
            axes[0][2 * si + 1].plot(xs, cost, ls, color=colour, label=label, lw=1.2)
        # SST propagates one control per step, an expansion all of a vertex's: x = propagations / controls.
        succ, cost = _curves(feas, lambda p: p.find("sst"), xs, lambda r, s: s[0] / controls)
        axes[0][2 * si].plot(xs, succ, color="#808080", label="SST (propagations / controls)", lw=1.2)
        axes[0][2 * si + 1].plot(xs, cost, color="#808080", lw=1.2)
        axes[0][2 * si].set_title(f"{system} Success (n = {len(feas)})", fontsize=9)
        axes[0][2 * si + 1].set_title(f"{system} Cost / best known", fontsize=9)
        for ax in axes[0][2 * si:2 * si + 2]:
            ax.set_xscale("log")
            ax.set_xlabel("expansions (both directions)", fontsize=8)
            ax.tick_params(labelsize=7)
        axes[0][2 * si].set_ylim(0, 1)
    axes[0][0].legend(fontsize=6)
    fig.suptitle(f"H=inf, near-meet mode {mode}", fontsize=10)
    return _save(fig, out, f"fig9_success_cost_{mode}.png")


def fig_bstar(study, mode, out):
    fig, ax = plt.subplots(figsize=(6, 4))
    shown = 0
    for system in study.systems:
        cs = [c for c in study.cell(system, mode, -1, 1.0) if c["factors"]["bstar"] > 0]
        ax.scatter([c["factors"]["e_uni"] for c in cs], [c["factors"]["bstar"] for c in cs], s=10, label=f"{system} (n={len(cs)})")
        shown += len(cs)
    ax.axhline(1.0, color="grey", lw=0.8, ls="--")
    if shown:  # a log axis needs a positive value
        ax.set_xscale("log")
        ax.set_yscale("log")
    else:
        ax.text(0.5, 0.5, "no problem with both best-cost paths", ha="center", transform=ax.transAxes)
    ax.set_xlabel("forward IGHA* expansions to its best path (E_uni)")
    ax.set_ylabel("B* = b_ideal / b_bi")
    ax.set_title(f"B* for the best-cost paths (H=inf, LCR), near-meet mode {mode}", fontsize=9)
    ax.legend(fontsize=7)
    return _save(fig, out, f"bstar_{mode}.png")


def fig_closed_loop(missions_by_label, out):
    """H5: share of missions completed by each time, per planner and budget (darker: fewer expansions)."""
    fig, axes = plt.subplots(1, len(missions_by_label), figsize=(5 * len(missions_by_label), 3.4), squeeze=False)
    for ai, (label, missions) in enumerate(missions_by_label.items()):
        ax = axes[0][ai]
        configs = sorted({(r["planner"], r["expansions_per_plan"]) for r in missions}, key=lambda c: (c[0], -c[1]))
        budgets = sorted({c[1] for c in configs}, reverse=True)
        t = np.linspace(0, max([r["time_s"] for r in missions] + [1.0]), 200)
        for planner, budget in configs:
            rs = [r for r in missions if r["planner"] == planner and r["expansions_per_plan"] == budget]
            done = np.array([np.mean([r["success"] and r["time_s"] <= x for r in rs]) for x in t])
            fewer = budgets.index(budget) / max(1, len(budgets) - 1)  # 0 for the largest budget, 1 the smallest
            base = np.array(matplotlib.colors.to_rgb(BI_GREEN[0] if "bi" in planner.lower() else IGHA_PURPLE))
            colour = base + (1 - base) * 0.6 * (1 - fewer)  # the largest budget mixed towards white
            ax.plot(t, done, color=colour, label=f"{planner} {budget} (n={len(rs)})", lw=1.3)
        ax.set_ylim(0, 1)
        ax.set_xlabel("simulated time (s)")
        ax.set_ylabel("share of missions completed")
        ax.set_title(f"In-the-loop performance: {label}", fontsize=9)
        ax.legend(fontsize=6)
    return _save(fig, out, "closed_loop.png")
