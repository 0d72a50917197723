#!/usr/bin/env python3
"""How noisy a run's mean flow velocity is: the numbers behind the README's
"What resolving the velocity claims would take" (the default tier's flow
study).

For each flow.csv (granseg run's t, mean_vx, ... table), over t >= --from:
the mean of mean_vx, its relative standard deviation, its integrated
autocorrelation time tau = dt (1 + 2 sum_k rho_k) (the sum stopped at the
first negative rho_k), the relative standard error of the mean that tau
implies, sd / mean * sqrt(tau / T), and the means of consecutive --block
second windows with their relative spread (sample standard deviation).

    scripts/flow_noise.py results/record/nath3d-size_ratio-1.2/flow.csv ...

Standard library only (no numpy on these machines).
"""
import argparse
import math
import sys


def read_flow(path):
    t, v = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or line.startswith("t,"):
                continue
            cols = line.split(",")
            t.append(float(cols[0]))
            v.append(float(cols[1]))
    return t, v


def mean_sd(x, ddof=0):
    m = sum(x) / len(x)
    return m, math.sqrt(sum((y - m) ** 2 for y in x) / (len(x) - ddof))


def autocorrelation_time(x, dt):
    m, sd = mean_sd(x)
    var, n, s = sd * sd, len(x), 0.0
    for k in range(1, n // 3):
        rho = sum((x[i] - m) * (x[i + k] - m) for i in range(n - k)) / ((n - k) * var)
        if rho < 0:
            break
        s += rho
    return dt * (1.0 + 2.0 * s)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("flow_csv", nargs="+")
    ap.add_argument("--from", dest="t_from", type=float, default=10.0, help="start of the window [s] (10)")
    ap.add_argument("--block", type=float, default=5.0, help="block length [s] (5)")
    args = ap.parse_args()
    print("file,T_s,mean_m_s,rel_sd,tau_s,rel_stderr,block_means,rel_block_spread")
    for path in args.flow_csv:
        t, v = read_flow(path)
        kept = [(a, b) for a, b in zip(t, v) if a >= args.t_from]
        if len(kept) < 10:
            sys.exit(f"{path}: fewer than 10 samples after t = {args.t_from} s")
        dt = (t[-1] - t[0]) / (len(t) - 1)
        x = [b for _, b in kept]
        span = len(x) * dt
        m, sd = mean_sd(x)
        tau = autocorrelation_time(x, dt)
        blocks = []
        lo = kept[0][0]
        while lo + args.block <= kept[-1][0] + 0.5 * dt:
            w = [b for a, b in kept if lo <= a < lo + args.block]
            blocks.append(sum(w) / len(w))
            lo += args.block
        bm, bsd = mean_sd(blocks, ddof=1) if len(blocks) > 1 else (float("nan"), float("nan"))
        print(f"{path},{span:.1f},{m:.4f},{sd / m:.4f},{tau:.2f},{sd / m * math.sqrt(tau / span):.4f},"
              f"{' '.join(f'{b:.3f}' for b in blocks)},{bsd / bm:.4f}")


if __name__ == "__main__":
    main()
