#!/usr/bin/python3
"""bench/modal_peer.py -- peers of bench/bench_modal.c, run by bench/modal.sh.

  modal_peer.py scipy K.mtx M.mtx NMODES OUT.freq   SciPy eigsh shift-invert (sigma = 0,
                                                    ARPACK + SuperLU), prints a BENCH line
  modal_peer.py ccxdat JOB.dat NMODES OUT.freq [FMIN FMAX]
                                                    frequencies [Hz] from a ccx .dat (only
                                                    those in [FMIN, FMAX] when given)
  modal_peer.py compare REF.freq OTHER.freq         largest relative frequency difference
"""
import resource
import sys
import time

import numpy as np


def scipy_peer(kf, mf, n, out):
    import scipy.io
    import scipy.sparse.linalg as sla
    K = scipy.io.mmread(kf).tocsc()
    M = scipy.io.mmread(mf).tocsc()
    t0, c0 = time.perf_counter(), time.process_time()
    w = sla.eigsh(K, k=n, M=M, sigma=0.0, which="LM", return_eigenvectors=False)
    t, c = time.perf_counter() - t0, time.process_time() - c0
    f = np.sqrt(np.sort(w)) / (2 * np.pi)
    np.savetxt(out, f, fmt="%.15e")
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"BENCH scipy {t:.3f} {rss:.1f} nan {c:.3f}")


def ccx_dat(dat, n, out, fmin=None, fmax=None):
    f, mode, skip = [], 0, 0
    for line in open(dat):
        if "E I G E N V A L U E   O U T P U T" in line:
            mode, skip = 1, 4
            continue
        if "P A R T I C I P A T I O N" in line:
            mode = 0
        if mode and skip:
            skip -= 1
            continue
        p = line.split()
        if mode and len(p) >= 4 and p[0].isdigit():
            v = float(p[3])
            if fmin is None or fmin <= v <= fmax:
                f.append(v)
    np.savetxt(out, np.array(f[:n]), fmt="%.15e")


def compare(a, b):
    x, y = np.loadtxt(a, ndmin=1), np.loadtxt(b, ndmin=1)
    n = min(len(x), len(y))
    print(f"{np.max(np.abs(x[:n] - y[:n]) / x[:n]):.3e} {n}")


if __name__ == "__main__":
    cmd = sys.argv[1]
    if cmd == "scipy":
        scipy_peer(sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5])
    elif cmd == "ccxdat":
        rng = [float(v) for v in sys.argv[5:7]] if len(sys.argv) >= 7 else [None, None]
        ccx_dat(sys.argv[2], int(sys.argv[3]), sys.argv[4], *rng)
    elif cmd == "compare":
        compare(sys.argv[2], sys.argv[3])
    else:
        sys.exit("modal_peer.py: unknown command " + cmd)
