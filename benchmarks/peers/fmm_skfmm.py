#!/usr/bin/env python3
"""scikit-fmm against film_fmm on the same grids, in the same run, and the ratio table.

For each grid (FILM-like rooms 240² ... 4000², an object goal, free space, clutter) and order 1/2:
  skfmm      skfmm.distance(masked phi)                      (plain call)
  skfmm_film the same plus FILM's filling of masked cells with max + 1 (FILM_SPEC §2.5)
  heap       film_fmm, exact binary heap (scikit-fmm-identical values)
  untidy     film_fmm, untidy O(1) queue (textbook order-2 rule)
  exit       film_fmm, untidy queue, early exit at the agent's 11x11 window (what FILM reads), with
             --no-field: the values stay in the workspace, as in FILM's navigator (no H×W copy)
  exit*      the same with the FMM* heuristic (weight 0.5)
  exit@agent film_fmm, untidy queue, the agent's cell as the only query with --query-level: every cell
             up to the agent's distance is frozen, which is all FILM's short-term goal compares
             (planning_config::exit_at_agent_level, the navigator's default; same decisions)
Times are medians of thread CPU time (the machine is shared; wall time would mostly measure the run
queue); film_fmm reports its solve time without file I/O (cpu_ms), and each film_fmm timing is the
fastest of --processes processes (default 3: one process's timings can sit in a slow mode). The agent sits
about 2 m (40 cells) of path away from the goal, a typical FILM decision distance.

usage: fmm_skfmm.py --film-fmm PATH [--sizes 240,480,960,1920,4000] [--repeat 15] [--processes 3]
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

try:
    import numpy as np
    import skfmm
except ImportError as e:
    print(f"skipping: {e}")
    sys.exit(77)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "fmm"))
import fmm_grids  # noqa: E402


def median_time(fn, repeat):
    # Thread CPU time: on a shared, loaded machine wall time mostly measures the run queue.
    ts = []
    for _ in range(repeat):
        t = time.thread_time()
        fn()
        ts.append(time.thread_time() - t)
    return float(np.median(ts)) * 1e3


def film(exe, tmp, args, repeat, processes, frozen=False):
    # The fastest of `processes` processes' medians: on these machines one process's timings sit in
    # one of two modes up to ~40 % apart (the workspace's physical pages, docs/fmm.md), so a single
    # process can mislead.
    best, n = None, 0
    for _ in range(max(1, processes)):
        r = subprocess.run([exe, *args, "--repeat", str(repeat)], capture_output=True, text=True, cwd=tmp)
        if r.returncode != 0:
            raise RuntimeError(r.stderr)
        ms = float(r.stderr.split("cpu_ms=")[1].split()[0])
        n = int(r.stderr.split("frozen=")[1].split()[0])
        best = ms if best is None else min(best, ms)
    return (best, n) if frozen else best


def agent_window(m, src, d):
    """The agent's cell, about 40 cells (2 m) of path from the goal, and its 11x11 window."""
    reach = np.isfinite(d)
    target = min(40.0, np.nanmax(np.where(reach, d, np.nan)))
    cand = np.argwhere(reach & (np.abs(d - target) < 2.0))
    r, c = cand[len(cand) // 2]
    rr, cc = np.mgrid[max(0, r - 5):min(m.shape[0], r + 6), max(0, c - 5):min(m.shape[1], c + 6)]
    return np.array([[r, c]], np.int32), np.stack([rr.ravel(), cc.ravel()], 1).astype(np.int32)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--film-fmm", required=True)
    ap.add_argument("--sizes", default="240,480,960,1920,4000")
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--processes", type=int, default=3,
                    help="film_fmm processes per timing; the fastest process's median is reported")
    a = ap.parse_args()
    a.film_fmm = os.path.abspath(a.film_fmm)
    sizes = [int(s) for s in a.sizes.split(",")]
    grids = [(f"room{n}", *fmm_grids.film_room(n, 1)) for n in sizes]
    grids[1:1] = [("room240-object", *fmm_grids.film_room(240, 101, object_goal=True)),
                  ("free240-centre", *fmm_grids.free(240)), ("free240-corner", *fmm_grids.free(240, True)),
                  ("clutter240", *fmm_grids.random_obstacles(240, 0.3, 0))]
    print(f"# scikit-fmm {skfmm.__version__} vs film_fmm, medians in ms; ratios = skfmm / film")
    hdr = ("grid", "order", "reached", "skfmm", "skfmm_film", "heap", "untidy", "exit", "exit*", "exit@agent",
           "x heap", "x untidy", "x exit", "x exit*", "x exit@agent", "ns/cell untidy", "frozen exit",
           "frozen exit@agent", "ns/cell exit")
    print("| " + " | ".join(hdr) + " |")
    print("|" + "---|" * len(hdr))
    with tempfile.TemporaryDirectory() as tmp:
        for name, m, src in grids:
            np.save(os.path.join(tmp, "m.npy"), m)
            np.save(os.path.join(tmp, "s.npy"), src)
            n = m.shape[0] * m.shape[1]
            rep = max(1, min(a.repeat, int(a.repeat * 240 * 240 / n)))
            for order in (1, 2):
                phi = np.ma.MaskedArray(np.ones(m.shape), m == 0)
                phi[src[:, 0], src[:, 1]] = 0

                def plain():
                    return skfmm.distance(phi, dx=1, order=order)

                def film_way():
                    dd = skfmm.distance(phi, dx=1, order=order)
                    return np.ma.filled(dd, np.max(dd) + 1)

                t_sk = median_time(plain, rep)
                t_skf = median_time(film_way, rep)
                d = np.ma.filled(plain().astype(float), np.inf)
                agent, q = agent_window(m, src, d)
                np.save(os.path.join(tmp, "q.npy"), q)
                np.save(os.path.join(tmp, "a.npy"), agent)
                base = ["--mask", "m.npy", "--sources", "s.npy", "--order", str(order), "--unblock-sources"]
                frep = max(3, rep * 4)
                t_heap = film(a.film_fmm, tmp, base, frep, a.processes)
                t_unt = film(a.film_fmm, tmp, base + ["--queue", "untidy", "--textbook"], frep, a.processes)
                exit_args = base + ["--queue", "untidy", "--textbook", "--query", "q.npy", "--no-field"]
                t_exit, n_exit = film(a.film_fmm, tmp, exit_args, frep * 5, a.processes, frozen=True)
                t_star = film(a.film_fmm, tmp, exit_args + ["--heuristic"], frep * 5, a.processes)
                level_args = base + ["--queue", "untidy", "--textbook", "--query", "a.npy", "--query-level", "--no-field"]
                t_lev, n_lev = film(a.film_fmm, tmp, level_args, frep * 5, a.processes, frozen=True)
                reached = int(np.isfinite(d).sum())
                row = (name, order, reached, f"{t_sk:.2f}", f"{t_skf:.2f}", f"{t_heap:.3f}", f"{t_unt:.3f}",
                       f"{t_exit:.3f}", f"{t_star:.3f}", f"{t_lev:.3f}", f"{t_sk / t_heap:.1f}",
                       f"{t_sk / t_unt:.1f}", f"{t_skf / t_exit:.1f}", f"{t_skf / t_star:.1f}", f"{t_skf / t_lev:.1f}",
                       f"{t_unt * 1e6 / reached:.1f}", n_exit, n_lev, f"{t_exit * 1e6 / n_exit:.1f}")
                print("| " + " | ".join(str(x) for x in row) + " |", flush=True)


if __name__ == "__main__":
    sys.exit(main())
