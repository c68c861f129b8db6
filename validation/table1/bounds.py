#!/usr/bin/python3
"""What the stiffness parameters of meshes/icf_coach/table1_targets.yaml can do for the Table 1 targets,
linearised at the default coach: from the measured relative sensitivities s_kj = (p_j/f_k) ∂f_k/∂p_j
(sensitivity.csv and update.csv of `carbody update` with max_iterations: 0, which solves the
default model once), Δln f_k ≈ Σ_j s_kj Δln p_j, and a
linear programme (scipy HiGHS) over the box ln(lower/p⁰) ≤ Δln p_j ≤ ln(upper/p⁰) of the targets
file: the highest each target frequency can reach while the first vertical bending is held at its
Table 1 value (12.14 Hz).

  validation/table1/bounds.py validation/table1/sensitivity_default.csv \
      validation/table1/update_default.csv [--factor 2]
"""
import argparse
import csv
import math

import numpy as np
from scipy.optimize import linprog

TABLE1_HZ = {"diagonal distortion": 8.79, "1st vertical bending": 12.14,
             "1st lateral bending": 16.87, "1st torsion": 19.87}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sensitivity_csv")
    parser.add_argument("update_csv", help="its frequency_before_hz: the default model's modes")
    parser.add_argument("--factor", type=float, default=2.0,
                        help="every parameter within [1/factor, factor] x its default value")
    args = parser.parse_args()
    with open(args.sensitivity_csv, newline="") as f:
        rows = {r["target"]: r for r in csv.DictReader(f)}
    with open(args.update_csv, newline="") as f:
        default_hz = {r["target"]: float(r["frequency_before_hz"]) for r in csv.DictReader(f)}
    names = [k for k in next(iter(rows.values())).keys() if k != "target"]
    s = {t: np.array([float(rows[t][n]) for n in names]) for t in TABLE1_HZ}
    box = [(-math.log(args.factor), math.log(args.factor))] * len(names)
    hold = math.log(TABLE1_HZ["1st vertical bending"] / default_hz["1st vertical bending"])
    print(f"| target | Table 1 [Hz] | default [Hz] | highest reachable [Hz] | lowest reachable [Hz] "
          f"| parameters at the highest ({', '.join(names)}) |")
    print("|---|---:|---:|---:|---:|---|")
    for target, paper in TABLE1_HZ.items():
        if target == "1st vertical bending":
            continue
        hi = linprog(-s[target], A_eq=[s["1st vertical bending"]], b_eq=[hold], bounds=box)
        lo = linprog(s[target], A_eq=[s["1st vertical bending"]], b_eq=[hold], bounds=box)
        f_hi = default_hz[target] * math.exp(-hi.fun)
        f_lo = default_hz[target] * math.exp(lo.fun)
        factors = ", ".join(f"{math.exp(x):.2f}" for x in hi.x)
        print(f"| {target} | {paper:.2f} | {default_hz[target]:.2f} | {f_hi:.2f} | {f_lo:.2f} "
              f"| {factors} |")


if __name__ == "__main__":
    main()
