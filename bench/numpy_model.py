#!/usr/bin/env python3
"""The paper's Fig. 1 noise-propagation sweep (docs/noise.md) in NumPy, for a
side-by-side timing with bench/bench_model.cpp (see bench/run_model_side_by_side.sh).

Same work as plumb::run_monte_carlo: for every inclination and every toolface
point, draw N noise triples (normal, per-axis sigma), add them to the ideal
normalized projections x = sin(inc) sin(tf), y = sin(inc) cos(tf), z = cos(inc),
and compute toolface (eq. 1), inclination (eq. 2) and azimuth (consistent
eq. 3, noise-free magnetometer at azimuth AZI and dip DIP); per point take the
RMS of the wrapped toolface and azimuth deviations from their circular means,
the circular sd sqrt(-2 ln R) and the sd of inclination; average over toolface.

Vectorized honestly: one inclination (all its toolface points and draws, an
array of shape (n_tf, N)) per step, NumPy's own Generator (PCG64, ziggurat
normals), ufuncs only, no Python loop over draws or toolface points.

Usage: numpy_model.py [--samples N] [--inc FROM:TO:STEP] [--tf-step DEG] [--seed N] [--repeat R]
Prints the timing (best of R) and a short check of the result.
"""
import argparse
import math
import time

import numpy as np

# The paper's sigmas, normalized units, after averaging a frame: the values of
# plumb::paper::sigma_x, sigma_y, sigma_z (include/plumb/core/paper.hpp).
SIGMA = (1.274e-4, 1.223e-4, 1.211e-4)
AZI_DEG = 45.0
DIP_DEG = 70.0


def wrapped_rms_and_circ_sd(angle):
    """Per row: RMS of wrap(angle - circular mean), and sqrt(-2 ln R)."""
    c = np.cos(angle).mean(axis=1)
    s = np.sin(angle).mean(axis=1)
    mean = np.arctan2(s, c)
    dev = np.remainder(angle - mean[:, None] + np.pi, 2.0 * np.pi) - np.pi
    rms = np.sqrt(np.mean(dev * dev, axis=1))
    r = np.minimum(np.hypot(c, s), 1.0)
    return rms, np.sqrt(-2.0 * np.log(r))


def sweep(incs_deg, tf_step_deg, samples, seed, sigma=SIGMA):
    rng = np.random.default_rng(seed)
    tf = np.deg2rad(np.arange(0.0, 360.0, tf_step_deg))[:, None]  # (n_tf, 1)
    sx, sy, sz = sigma
    azi, dip = math.radians(AZI_DEG), math.radians(DIP_DEG)
    rows = []
    for inc_deg in incs_deg:
        th = math.radians(inc_deg)
        # Magnetometer reading in tool axes: R^T b_ned, R = Rz(azi) Ry(inc) Rz(tf + 90 deg)
        bx, bz = math.cos(dip), math.sin(dip)
        v1x, v1y, v1z = math.cos(azi) * bx, -math.sin(azi) * bx, bz
        v2x, v2y, v2z = math.cos(th) * v1x - math.sin(th) * v1z, v1y, math.sin(th) * v1x + math.cos(th) * v1z
        psi = tf + np.pi / 2
        fx = np.cos(psi) * v2x + np.sin(psi) * v2y
        fy = -np.sin(psi) * v2x + np.cos(psi) * v2y
        fz = v2z
        noise = rng.standard_normal((3, tf.shape[0], samples))
        x = math.sin(th) * np.sin(tf) + sx * noise[0]
        y = math.sin(th) * np.cos(tf) + sy * noise[1]
        z = math.cos(th) + sz * noise[2]
        rho2 = x * x + y * y
        phi = np.arctan2(x, y)                      # eq. (1)
        theta = np.arctan2(np.sqrt(rho2), z)        # eq. (2)
        r = np.sqrt(rho2 + z * z)
        alpha = np.arctan2(r * (x * fy - y * fx), fz * rho2 - z * (x * fx + y * fy))  # consistent eq. (3)
        tf_rms, tf_csd = wrapped_rms_and_circ_sd(phi)
        az_rms, _ = wrapped_rms_and_circ_sd(alpha)
        inc_sd = theta.std(axis=1)
        rows.append((inc_deg, math.degrees(tf_rms.mean()), math.degrees(tf_csd.mean()),
                     math.degrees(inc_sd.mean()), math.degrees(az_rms.mean())))
    return rows


def parse_range(text):
    a, b, s = (float(v) for v in text.split(":"))
    n = int(math.floor((b - a) / s + 1e-9)) + 1
    return [a + i * s for i in range(n)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=10000)
    ap.add_argument("--inc", default="0.05:20:0.05")
    ap.add_argument("--tf-step", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=1)
    a = ap.parse_args()
    incs = parse_range(a.inc)
    n_tf = len(np.arange(0.0, 360.0, a.tf_step))
    best = math.inf
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        rows = sweep(incs, a.tf_step, a.samples, a.seed)
        best = min(best, time.perf_counter() - t0)
    draws = len(incs) * n_tf * a.samples
    mean_inc = sum(r[3] for r in rows) / len(rows)
    print(f"numpy {np.__version__}: {len(incs)} inclinations x {n_tf} toolfaces x {a.samples} draws "
          f"= {draws} draws in {best:.3f} s ({best / draws * 1e9:.2f} ns/draw)")
    print(f"mean_sigma_inc_deg {mean_inc:.5g}; at inc {rows[0][0]:g} deg sigma_tf_deg {rows[0][1]:.5g}, "
          f"at inc {rows[-1][0]:g} deg sigma_tf_deg {rows[-1][1]:.5g}")
    print(f"seconds {best:.6f}")


if __name__ == "__main__":
    main()
