#!/usr/bin/env python3
"""film's map morphology against SciPy / scikit-image on the same masks, in the same run.

The masks are those of benchmarks/map/bench_morphology.cpp (room-like, about 4 % of the cells on in
short wall segments; std::mt19937_64 seeded 7), rebuilt here with a Python std::mt19937_64, which is
checked against the C++ standard's reference value (the 10,000th output of the default seed). For each kernel and size (240², FILM's map, and
960²) the script times:
  square(4)  scipy.ndimage.binary_dilation with a 4x4 structure (FILM_SPEC §2.2; scipy's origin,
             which film::dilate_square reproduces)
  disk(4)    the same with skimage.morphology.disk(4) (§1.11)
  cross(10)  the same with FILM's cross of degree 10 and half thickness 2 (§2.4: a 21x21 plus of
             5-cell-wide bands)
  label      skimage.measure.label(connectivity=2) (8-connected components)
and runs film_bench_map (Google Benchmark, CPU time) for film's kernels, then prints the table of
medians and ratios. Peer times are CPU time (time.process_time) of single calls, median of --repeat.

usage: map_scipy.py --bench PATH/film_bench_map [--repeat 30]
"""
import argparse
import json
import subprocess
import sys
import time

try:
    import numpy as np
    import scipy.ndimage as ndi
    import skimage.measure
    import skimage.morphology
except ImportError as e:
    print(f"skipping: {e}")
    sys.exit(77)

MASK64 = (1 << 64) - 1


class MT19937_64:
    """std::mt19937_64 (the C++ standard's parameters)."""

    def __init__(self, seed):
        self.mt = [0] * 312
        self.mt[0] = seed & MASK64
        for i in range(1, 312):
            prev = self.mt[i - 1]
            self.mt[i] = (6364136223846793005 * (prev ^ (prev >> 62)) + i) & MASK64
        self.index = 312

    def _twist(self):
        mt = self.mt
        for i in range(312):
            x = (mt[i] & 0xFFFFFFFF80000000) | (mt[(i + 1) % 312] & 0x7FFFFFFF)
            xa = x >> 1
            if x & 1:
                xa ^= 0xB5026F5AA96619E9
            mt[i] = mt[(i + 156) % 312] ^ xa
        self.index = 0

    def __call__(self):
        if self.index >= 312:
            self._twist()
        y = self.mt[self.index]
        self.index += 1
        y ^= (y >> 29) & 0x5555555555555555
        y ^= (y << 17) & 0x71D67FFFEDA60000
        y ^= (y << 37) & 0xFFF7EEE000000000
        y ^= y >> 43
        return y & MASK64


def check_generator():
    # The C++ standard fixes the 10000th output of a default-constructed std::mt19937_64 (seed 5489).
    g = MT19937_64(5489)
    for _ in range(9999):
        g()
    if g() != 9981545732273789042:
        raise SystemExit("map_scipy.py: the Python mt19937_64 does not match the C++ standard's")


def make_mask(n):
    """bench_morphology.cpp's make_mask(n), output for output."""
    m = np.zeros((n, n), np.uint8)
    g = MT19937_64(7)
    for _ in range(n * n // 300):
        r, c, length = g() % n, g() % n, 3 + g() % 20
        horiz = g() % 2 == 0
        for i in range(length):
            if horiz:
                m[r, (c + i) % n] = 1
            else:
                m[(r + i) % n, c] = 1
    return m


def cross_structure(degree=10, half=2):
    s = np.zeros((2 * degree + 1, 2 * degree + 1), bool)
    s[:, degree - half:degree + half + 1] = True
    s[degree - half:degree + half + 1, :] = True
    return s


PEERS = {
    0: ("square(4)", "scipy binary_dilation", lambda m: ndi.binary_dilation(m, structure=np.ones((4, 4), bool))),
    1: ("disk(4)", "scipy binary_dilation", lambda m: ndi.binary_dilation(m, structure=skimage.morphology.disk(4))),
    2: ("cross(10)", "scipy binary_dilation", lambda m: ndi.binary_dilation(m, structure=cross_structure())),
    3: ("label", "skimage label", lambda m: skimage.measure.label(m, connectivity=2)),
}


def peer_ms(fn, m, repeat):
    ts = []
    for _ in range(repeat):
        t = time.process_time()
        fn(m)
        ts.append(time.process_time() - t)
    return float(np.median(ts)) * 1e3


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", required=True, help="film_bench_map")
    ap.add_argument("--repeat", type=int, default=30)
    a = ap.parse_args()
    check_generator()
    r = subprocess.run([a.bench, "--benchmark_format=json", "--benchmark_repetitions=5",
                        "--benchmark_report_aggregates_only=true", "--benchmark_filter=bm_morphology"],
                       capture_output=True, text=True, check=True)
    film = {}
    for b in json.loads(r.stdout)["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        # name: bm_morphology/n:240/op:0_median
        parts = dict(p.split(":") for p in b["run_name"].split("/")[1:])
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0}[b["time_unit"]]
        film[(int(parts["n"]), int(parts["op"]))] = b["cpu_time"] * scale
    masks = {n: make_mask(n) for n in (240, 960)}
    print("# film_bench_map vs SciPy / scikit-image, CPU time, medians in ms; ratio = peer / film")
    print(f"# masks: {', '.join(f'{n}² {100.0 * masks[n].mean():.1f} % on' for n in masks)}")
    print("| kernel | n | film ms | peer | peer ms | ratio |")
    print("|---|---:|---:|---|---:|---:|")
    for op, (name, peer, fn) in PEERS.items():
        for n, m in masks.items():
            p = peer_ms(fn, m.astype(bool), a.repeat)
            f = film[(n, op)]
            print(f"| {name} | {n}² | {f:.3f} | {peer} | {p:.3f} | {p / f:.1f}× |")


if __name__ == "__main__":
    main()
