"""Tailwater depth at stations of a channel run, from frames.parquet or the
complete parts of a run still going (DIR/.frames.parts/part-*.parquet).

usage: python3 tools/station_depth.py RUN_DIR [t_from]

Depth per column three spacings wide: top of the particle column standing on
the bed (a gap over two spacings ends it) plus half a spacing, averaged over
a 0.1 m window (the tailgate's measure, sph-core/src/outflow.rs).
"""
import glob
import json
import sys

import numpy as np
import pyarrow.parquet as pq


def tables(run):
    files = sorted(glob.glob(f"{run}/.frames.parts/part-*.parquet")) or [f"{run}/frames.parquet"]
    for f in files:
        yield pq.read_table(f), pq.ParquetFile(f).metadata.metadata


def depth(x, y, xc, dx, bed=0.0):
    n = max(1, round(0.1 / (3 * dx)))
    w = 0.1 / n
    tops = []
    for c in range(n):
        sel = np.sort(y[(x >= xc - 0.05 + c * w) & (x < xc - 0.05 + (c + 1) * w)])
        top = None
        for yy in sel:
            reach = bed if top is None else top
            if yy - reach <= 2 * dx:
                top = max(yy, reach)
        tops.append(0.0 if top is None else top + 0.5 * dx - bed)
    return float(np.mean(tops))


def main():
    run = sys.argv[1]
    t_from = float(sys.argv[2]) if len(sys.argv) > 2 else 0.0
    meta = None
    rows = []
    for tb, kv in tables(run):
        if meta is None:
            meta = json.loads(kv[b"geometry"])
        T = tb.column("t").to_numpy()
        X = tb.column("x").to_numpy()
        Y = tb.column("y").to_numpy()
        for t in np.unique(T):
            m = T == t
            rows.append((t, X[m], Y[m]))
    ch = meta["channel"]
    dx, xo, yt = ch["spacing"], ch["x_outflow"], ch["yt"]
    stations = [xo - 0.9, xo - 0.6, xo - 0.3, xo - 0.1]
    print("t [s]  " + "  ".join(f"x={s:.2f}" for s in stations) + f"   (yt = {yt})")
    means = np.zeros(len(stations))
    count = 0
    for t, x, y in rows:
        d = [depth(x, y, s, dx) for s in stations]
        if abs(t - round(t)) < 1e-6 and round(t) % 2 == 0:
            print(f"{t:5.1f}  " + "  ".join(f"{v:.4f}" for v in d))
        if t >= t_from:
            means += d
            count += 1
    if count:
        means /= count
        print(f"mean over t >= {t_from}: " + "  ".join(f"{v:.4f} ({100 * (v / yt - 1):+.1f} %)" for v in means))


if __name__ == "__main__":
    main()
