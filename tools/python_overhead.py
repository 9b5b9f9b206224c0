#!/usr/bin/python3
"""What the Python binding adds to an NN batch: the wall time of
`Index.knn/within/nearest(Q)` from Python (NumPy in and out) against the
same C++ loop over the same index and queries without the binding
(`Index._index._cpp_seconds`), A B A B interleaved, median ratio with its
range. n states and m queries uniform in the space (fixed seeds), k = k_n
and r = r_n of Eq. 1 at n.

  PYTHONPATH=build/python tools/python_overhead.py [--n 100000] [--m 1000,10000] [--reps 7]
"""

import argparse
import statistics
import sys
import time

import nncd


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--spaces", default="SE3,SO3,R3")
    ap.add_argument("--n", type=int, default=100000)
    ap.add_argument("--m", default="1000,10000")
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--backend", default="kd_tree")
    args = ap.parse_args()
    print("| space | query | m | Python | C++ loop | ratio (median) | range |\n|---|---|---|---|---|---|---|")
    for spec in args.spaces.split(","):
        space = nncd.Space(spec)
        index = nncd.Index(spec, backend=args.backend).add(space.sample(args.n, seed=1))
        radius = nncd.radius(spec, args.n)
        k, r = int(radius["k_n"]), radius["r_n"]
        for m in map(int, args.m.split(",")):
            Q = space.sample(m, seed=2)
            for op, call, arg in (("nearest", lambda: index.nearest(Q), 0.0), ("knn", lambda: index.knn(Q, k), k),
                                  ("within", lambda: index.within(Q, r), r)):
                ratios, py_t, cpp_t = [], [], []
                call()  # warm
                for _ in range(args.reps):
                    t0 = time.perf_counter()
                    call()
                    a = time.perf_counter() - t0
                    b = index._index._cpp_seconds(op, Q, arg)
                    py_t.append(a)
                    cpp_t.append(b)
                    ratios.append(a / b)
                print(f"| {spec} | {op} | {m} | {statistics.median(py_t) * 1e3:.3g} ms | "
                      f"{statistics.median(cpp_t) * 1e3:.3g} ms | {statistics.median(ratios):.3f} | "
                      f"{min(ratios):.3f}-{max(ratios):.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
