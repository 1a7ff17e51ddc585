#!/usr/bin/env python3
"""FILM's per-decision scikit-fmm call against film_fmm on the FMM problems of real decisions.

The problems are recorded by film_record_fmm (examples/film_record_fmm.cpp) while the agent runs
episodes: the padded traversable map, the target cells and the agent's cell of a planning decision.
For each problem, in the same run:
  skfmm_film  FILM's call (FILM_SPEC §2.5): skfmm.distance of the masked map with the target cells
              set to 0 (which unmasks them), order 2, dx 1, then masked cells filled with max + 1
  heap@agent  film_fmm, exact binary heap (scikit-fmm's values bit for bit; what film's navigator
              runs), the agent's cell as the query with --query-level: every cell up to the agent's
              distance is frozen, all FILM's short-term goal compares (planning_config::exit_at_agent_level)
  untidy@agent the same with the untidy O(1) queue and the textbook order-2 rule (the fast path)
Times are medians of thread CPU time over --repeat solves (film_fmm's cpu_ms excludes file I/O).
Checks, per problem (--check-only: only these; exit 1 on a mismatch, the test film_fmm_recorded_problems):
every value the heap froze equals scikit-fmm's to 1e-9 (relative), every cell up to the agent's
distance froze, and both agree on whether the agent is reachable; the untidy queue's relative
difference at the agent is reported.

Prints the distribution of the ratios skfmm_film / film (quantiles, and by the agent's distance to
the target) and writes a picture of ratio against distance (--plot, matplotlib).

usage: fmm_decisions.py --problems DIR --film-fmm PATH [--repeat 7] [--limit N] [--plot ratios.png] [--check-only]
"""
import argparse
import json
import os
import subprocess
import sys

try:
    import numpy as np
    import skfmm
except ImportError as e:
    print(f"skipping: {e}")
    sys.exit(77)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fmm_skfmm import median_time  # noqa: E402  (thread-CPU-time median, ms)


def film_fmm(exe, args, repeat):
    r = subprocess.run([exe, *args, "--repeat", str(repeat)], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{exe} {' '.join(args)}: {r.stderr.strip()}")
    err = r.stderr
    return float(err.split("cpu_ms=")[1].split()[0]), int(err.split("frozen=")[1].split()[0])


def film_call(mask, sources):
    """FILM's FMMPlanner.set_multi_goal + the fill (FILM_SPEC §2.5), as a closure to time."""
    phi = np.ma.MaskedArray(np.ones(mask.shape), mask == 0)
    phi[sources[:, 0], sources[:, 1]] = 0

    def call():
        dd = skfmm.distance(phi, dx=1, order=2)
        return np.ma.filled(dd, np.max(dd) + 1)

    def plain():
        return np.ma.filled(skfmm.distance(phi, dx=1, order=2).astype(float), np.inf)

    return call, plain


def quantiles(x):
    q = np.percentile(x, [0, 10, 50, 90, 100])
    return " / ".join(f"{v:.1f}" for v in q)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--problems", required=True, help="film_record_fmm's --out folder")
    ap.add_argument("--film-fmm", required=True)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--limit", type=int, default=0, help="use at most N problems, evenly spaced (0 = all)")
    ap.add_argument("--plot", default="", help="write ratio against distance as a PNG")
    ap.add_argument("--check-only", action="store_true", help="only the value checks, no timing")
    ap.add_argument("--csv", default="", help="write one row per problem (times, ratios, distance, reuse)")
    a = ap.parse_args()
    exe = os.path.abspath(a.film_fmm)
    with open(os.path.join(a.problems, "problems.jsonl")) as f:
        problems = [json.loads(line) for line in f if line.strip()]
    if not problems:
        print(f"error: no problems in {a.problems}/problems.jsonl", file=sys.stderr)
        return 1
    if a.limit and len(problems) > a.limit:
        idx = np.linspace(0, len(problems) - 1, a.limit).round().astype(int)
        problems = [problems[i] for i in sorted(set(idx))]
    print(f"# {len(problems)} problems from {a.problems}; scikit-fmm {skfmm.__version__}, order 2, "
          f"medians of {a.repeat} solves (thread CPU time, ms)", flush=True)
    rows, bad = [], []
    for n, p in enumerate(problems):
        stem = os.path.join(a.problems, f"{p['problem']:05d}")
        mask, src, agent = (np.load(stem + s) for s in ("_mask.npy", "_sources.npy", "_agent.npy"))
        if len(src) == 0:
            continue  # no target (cannot happen for a planned decision; skfmm would raise)
        call, plain = film_call(mask, src)
        d = plain()
        r, c = int(agent[0, 0]), int(agent[0, 1])
        d_agent = float(d[r, c])
        base = ["--mask", stem + "_mask.npy", "--sources", stem + "_sources.npy", "--order", "2",
                "--unblock-sources", "--query", stem + "_agent.npy", "--query-level"]
        # Value check: the heap's field (frozen cells; +inf elsewhere) at the agent.
        out = stem + "_check.npy"
        film_fmm(exe, base + ["--out", out], 1)
        out_u = stem + "_check_untidy.npy"
        film_fmm(exe, base + ["--queue", "untidy", "--textbook", "--out", out_u], 1)
        field, field_u = np.load(out), np.load(out_u)
        os.remove(out)
        os.remove(out_u)
        h, u = float(field[r, c]), float(field_u[r, c])
        same_reach = np.isfinite(h) == np.isfinite(d_agent)
        rel = abs(h - d_agent) / max(d_agent, 1.0) if np.isfinite(d_agent) and np.isfinite(h) else 0.0
        rel_u = abs(u - d_agent) / max(d_agent, 1.0) if np.isfinite(d_agent) and np.isfinite(u) else 0.0
        # Every cell the heap froze has scikit-fmm's value, and every cell up to the agent's level froze.
        frozen = np.isfinite(field)
        worst = float(np.max(np.abs(field[frozen] - d[frozen]) / np.maximum(d[frozen], 1.0))) if frozen.any() else 0.0
        level = d_agent if np.isfinite(d_agent) else np.inf
        missing = int(np.sum(np.isfinite(d) & (d <= level) & ~frozen))
        if not same_reach or rel > 1e-9 or worst > 1e-9 or missing > 0:
            bad.append((p["problem"], d_agent, h, worst, missing))
        if a.check_only:
            rows.append((p["problem"], d_agent, 0.0, 0.0, 0.0, 0, 0, rel_u, int(np.isfinite(d).sum())))
            continue
        t_sk = median_time(call, a.repeat)
        t_heap, n_heap = film_fmm(exe, base + ["--no-field"], a.repeat * 5)
        t_unt, n_unt = film_fmm(exe, base + ["--queue", "untidy", "--textbook", "--no-field"], a.repeat * 5)
        rows.append((p["problem"], d_agent, t_sk, t_heap, t_unt, n_heap, n_unt, rel_u, int(np.isfinite(d).sum())))
        if (n + 1) % 25 == 0:
            print(f"# {n + 1}/{len(problems)} problems", file=sys.stderr, flush=True)
    print(f"value check: {len(rows) - len(bad)} of {len(rows)} problems agree with scikit-fmm (heap@agent: "
          f"every frozen value within 1e-9 relative, every cell up to the agent's level frozen, the same "
          f"reachability of the agent); untidy@agent max relative difference at the agent "
          f"{max(r[7] for r in rows):.2e}")
    for b in bad[:10]:
        print(f"  MISMATCH problem {b[0]}: scikit-fmm at the agent {b[1]!r}, film_fmm heap {b[2]!r}, worst frozen "
              f"relative difference {b[3]:.3e}, cells up to the level not frozen {b[4]}")
    if a.check_only:
        return 1 if bad else 0
    R = np.array([r[1:] for r in rows], dtype=float)
    dist, t_sk, t_heap, t_unt, n_heap, n_unt, reached = R[:, 0], R[:, 1], R[:, 2], R[:, 3], R[:, 4], R[:, 5], R[:, 7]
    x_heap, x_unt = t_sk / t_heap, t_sk / t_unt
    print()
    print("| | min / p10 / median / p90 / max |")
    print("|---|---|")
    print(f"| skfmm_film ms | {quantiles(t_sk)} |")
    print(f"| heap@agent ms | {quantiles(t_heap)} |")
    print(f"| untidy@agent ms | {quantiles(t_unt)} |")
    print(f"| x heap@agent | {quantiles(x_heap)} |")
    print(f"| x untidy@agent | {quantiles(x_unt)} |")
    print(f"| cells reached by skfmm | {quantiles(reached)} |")
    print(f"| cells frozen, heap@agent | {quantiles(n_heap)} |")
    print(f"| agent distance (cells) | {quantiles(dist[np.isfinite(dist)])} |")
    print(f"\nshare of problems at >= 50x: heap {np.mean(x_heap >= 50) * 100:.1f} %, untidy "
          f"{np.mean(x_unt >= 50) * 100:.1f} %; unreachable agent cell: {int(np.sum(~np.isfinite(dist)))}")
    print("\n| agent distance (cells) | problems | median skfmm_film ms | median heap@agent ms | median x heap | "
          "median x untidy |")
    print("|---|---:|---:|---:|---:|---:|")
    edges = [0, 10, 20, 40, 80, 160, np.inf]
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (dist >= lo) & (dist < hi)
        if sel.any():
            print(f"| {lo}–{hi} | {int(sel.sum())} | {np.median(t_sk[sel]):.2f} | {np.median(t_heap[sel]):.3f} | "
                  f"{np.median(x_heap[sel]):.1f} | {np.median(x_unt[sel]):.1f} |")
    sel = ~np.isfinite(dist)
    if sel.any():
        print(f"| unreachable | {int(sel.sum())} | {np.median(t_sk[sel]):.2f} | {np.median(t_heap[sel]):.3f} | "
              f"{np.median(x_heap[sel]):.1f} | {np.median(x_unt[sel]):.1f} |")
    by_id = {p["problem"]: p for p in problems}
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("problem,episode,planned_decision,reused,solves,agent_distance,skfmm_film_ms,heap_ms,untidy_ms,"
                    "frozen_heap,reached_skfmm\n")
            for r in rows:
                p = by_id[r[0]]
                f.write(f"{r[0]},{p['episode']},{p['planned_decision']},{int(p['reused'])},{p['solves']},{r[1]},"
                        f"{r[2]:.4f},{r[3]:.4f},{r[4]:.4f},{r[5]},{r[8]}\n")
        print(f"\nper problem: {a.csv}")
    # Where the navigator reused its distance field it ran no solve at all at that decision
    # (planning_config::reuse_distance_field): the ratios of the decisions it did solve.
    solved = np.array([not by_id[r[0]]["reused"] for r in rows])
    if solved.any() and not solved.all():
        print(f"\ndecisions that ran a solve (the others reused the field): {int(solved.sum())} of {len(rows)}; "
              f"x heap {quantiles(x_heap[solved])}, x untidy {quantiles(x_unt[solved])} (min / p10 / median / p90 / max); "
              f"agent distance {quantiles(dist[solved & np.isfinite(dist)])}")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
        fin = np.isfinite(dist)
        ax.scatter(dist[fin], x_heap[fin], s=8, alpha=0.6, label="heap@agent (the navigator's, exact)")
        ax.scatter(dist[fin], x_unt[fin], s=8, alpha=0.6, label="untidy@agent (fast path)")
        ax.axhline(50, color="k", lw=0.8, ls="--", label="50x")
        ax.set_xlabel("agent's distance to the target (cells of 5 cm)")
        ax.set_ylabel("FILM's scikit-fmm call / film_fmm (x)")
        ax.set_yscale("log")
        ax.set_title(f"{len(rows)} recorded planning decisions, order 2")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.plot)
        print(f"\npicture: {a.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
