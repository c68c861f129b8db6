#!/usr/bin/env python3
"""MBDyn runs carbody's reduced body as written: `carbody reduce` -> DIR/<stem>.fem + <stem>.mbd +
<stem>_clamped.mbd, then `mbdyn -f` on both inputs, and the eigenfrequencies MBDyn finds are
compared with carbody's.

References (independent of MBDyn's own reading of the file):
  free-floating: the reduced body's frequencies that carbody reports (JSON modes[].frequency_hz,
    sqrt(K_kk)/2pi of the M-orthonormal, K-diagonal basis; with I3 = I4 = 0 the floating frame
    decouples, so MBDyn must find six zero eigenvalues and exactly these);
  clamped: the same reduced model (rigid frame + modal coordinates, mass from I1, I2, I7, I3, I4,
    I6 of the JSON, the modal damping matrix of group 13) with the six DOFs of every interface node
    constrained to zero, solved here with numpy (null-space projection; |s| of the damped problem,
    which MBDyn's |s| is).
Also fails on any MBDyn warning that a modal matrix is not diagonal.

MBDyn's eigenvalues: alpha (alphar, alphai, beta) and dCoef of <out>_0.m (results output
precision 16); s = (ar^2 - b^2 + ai^2 + 2i b ai) / (((ar + b)^2 + ai^2) dCoef) (base/solver.cc,
do_eig); the undamped natural frequency is |s| / 2pi (modal damping from group 13).

Exit 0 pass, 1 fail, 77 skipped (no mbdyn on the PATH: MBDyn is no Debian package; building it
from source: validation/README.md, section "MBDyn").

  validation/mbdyn/check_mbdyn.py --carbody build/carbody [--model M] [--interface SPEC] [--work DIR]
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def mbdyn_frequencies(m_file):
    """(number of zero eigenvalues, sorted natural frequencies [Hz] of the oscillating pairs) of an
    MBDyn eigenanalysis .m file. Each damped mode is a conjugate pair (one counted, Im s > 0). A
    rigid mode has s = 0 twice, but LAPACK's balancing deflates one of each pair before the
    eigenvalues are written (the .out says "ILO=7 IHI=132": MBDyn 1.7.3 writes 126 of the 132
    eigenvalues of the free-floating body with 6 rigid DOFs and 60 modes, 6 zeros and 60 pairs), so
    one zero per rigid mode is expected; the algebraic equations of static nodes and joints give
    s = 0 as well, or an infinite s (beta = 0 up to round-off), so zeros are counted only in the
    free-floating case."""
    text = open(m_file).read()
    coef = float(re.search(r"dCoef\s*=\s*([-+0-9.eE]+)\s*;", text).group(1))
    block = re.search(r"alpha\s*=\s*\[(.*?)\];", text, re.S).group(1)
    rows = [list(map(float, r.split())) for r in block.split(";") if r.strip()]
    zeros, freqs = 0, []
    for ar, ai, b in rows:
        d = ((ar + b) ** 2 + ai * ai) * coef
        if d == 0.0:
            continue
        s = complex(ar * ar - b * b + ai * ai, 2.0 * b * ai) / d
        if abs(s) / (2.0 * math.pi) < 1e-3:
            zeros += 1
        elif abs(s) * coef > 1e6:
            continue  # beta ~ 0 up to round-off: an algebraic (constraint) equation, no mode
        elif s.imag > 0.0:
            freqs.append(abs(s) / (2.0 * math.pi))
    return zeros, np.array(sorted(freqs))


def skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def clamped_reference(body):
    """|s| / 2pi [Hz] of the damped reduced model with every interface node fixed (numpy)."""
    inv = body["invariants"]
    n = body["n_modes"]
    m = inv["I1"]
    s = np.array(inv["I2"])
    I7 = np.array(inv["I7"])
    I3 = np.array(inv["I3"]).reshape(3, n)
    I4 = np.array(inv["I4"]).reshape(3, n)
    # Coordinates: translation t, rotation theta (about the origin), modal q.
    M = np.zeros((6 + n, 6 + n))
    M[:3, :3] = m * np.eye(3)
    M[:3, 3:6] = -skew(s)
    M[3:6, :3] = skew(s)
    M[3:6, 3:6] = I7
    M[:3, 6:] = I3
    M[3:6, 6:] = I4
    M[6:, :3] = I3.T
    M[6:, 3:6] = I4.T
    M[6:, 6:] = np.array(body["generalized_mass"])
    K = np.zeros_like(M)
    K[6:, 6:] = np.array(body["generalized_stiffness"])
    C_damp = np.zeros_like(M)
    C_damp[6:, 6:] = np.array(body["modal_damping"])
    rows = []
    for node in body["nodes"]:
        if node["role"] != "interface":
            continue
        x = np.array(node["position"])
        shape = np.array(node["shape"])  # n x 6
        C = np.zeros((6, 6 + n))
        C[:3, :3] = np.eye(3)
        C[:3, 3:6] = -skew(x)  # theta x x
        C[3:6, 3:6] = np.eye(3)
        C[:, 6:] = shape.T
        rows.append(C)
    C = np.vstack(rows)
    _, sv, vt = np.linalg.svd(C)
    rank = int(np.sum(sv > 1e-10 * sv[0]))
    Z = vt[rank:].T
    Kc, Mc, Cc = Z.T @ K @ Z, Z.T @ M @ Z, Z.T @ C_damp @ Z
    # Damped, as MBDyn solves it (group 13): |s| of the quadratic eigenproblem
    # (s^2 Mc + s Cc + Kc) z = 0 through its first-order companion form. In the free-floating case
    # the modal damping is diagonal in the same coordinates as K and M, so |s| = omega exactly; here
    # the constraints couple the modes and |s| moves from the undamped omega by O(zeta^2).
    m = Mc.shape[0]
    A = np.block([[np.zeros((m, m)), np.eye(m)],
                  [-np.linalg.solve(Mc, Kc), -np.linalg.solve(Mc, Cc)]])
    s = np.linalg.eigvals(A)
    return np.array(sorted(abs(v) / (2.0 * math.pi) for v in s if v.imag > 0.0))


def run_mbdyn(mbdyn, mbd, out_stem):
    run = subprocess.run([mbdyn, "-f", mbd, "-o", out_stem], capture_output=True, text=True,
                         timeout=600)
    log = run.stdout + run.stderr
    if run.returncode != 0:
        raise SystemExit(f"mbdyn failed on {mbd} (exit {run.returncode}):\n{log[-3000:]}")
    return log


def compare(name, found, reference_hz, rigid, tolerance, table):
    """MBDyn's oscillating modes against the reference, in order; one written zero eigenvalue per
    rigid mode (rigid = None: zeros not checked, the model has algebraic equations)."""
    n_zero, elastic = found
    ok = (rigid is None or n_zero == rigid) and len(elastic) == len(reference_hz)
    worst = 0.0
    for k, (a, b) in enumerate(zip(elastic, reference_hz)):
        error = abs(a - b) / b
        worst = max(worst, error)
        table.append(f"| {name} | {k + 1} | {b:.6f} | {a:.6f} | {error:.1e} |")
    ok = ok and worst <= tolerance
    expected = "not checked" if rigid is None else rigid
    print(f"{name}: {n_zero} zero eigenvalues (expected {expected}), {len(elastic)} modes "
          f"(expected {len(reference_hz)}), max relative error {worst:.2e} "
          f"(tolerance {tolerance:.0e}): {'PASS' if ok else 'FAIL'}")
    return ok


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--carbody", required=True)
    parser.add_argument("--mbdyn", default=shutil.which("mbdyn"))
    parser.add_argument("--model", default=os.path.join(
        ROOT, "meshes", "examples", "underframe", "underframe.yaml"))
    parser.add_argument("--interface", default="group:pivots,E3")
    parser.add_argument("--work", default="mbdyn_check")
    parser.add_argument("--tolerance", type=float, default=1e-7)
    parser.add_argument("--cases", default="free-floating,clamped",
                        help="comma-separated: free-floating (<stem>.mbd), clamped (<stem>_clamped.mbd)")
    args = parser.parse_args()
    if not args.mbdyn:
        print("mbdyn not on the PATH: skipped (validation/README.md, section MBDyn, builds it)")
        return 77
    work = os.path.abspath(args.work)
    os.makedirs(work, exist_ok=True)
    reduce_dir = os.path.join(work, "reduced")
    cmd = [args.carbody, "reduce", args.model, "--out", reduce_dir, "-q"]
    if args.interface:
        cmd += ["--interface", args.interface]
    subprocess.run(cmd, check=True)
    stem = os.path.splitext(os.path.basename(args.model))[0]
    body = json.load(open(os.path.join(reduce_dir, stem + ".json")))
    carbody_hz = np.array(sorted(m["frequency_hz"] for m in body["modes"]))
    ok = True
    table = ["| case | mode | carbody [Hz] | MBDyn [Hz] | relative error |", "|---|---|---|---|---|"]
    cases = {"free-floating": ("free-floating", stem + ".mbd", carbody_hz,
                               6 if body["floating_frame"] else 0),
             "clamped": ("interface clamped", stem + "_clamped.mbd", clamped_reference(body), None)}
    for case, mbd, reference, rigid in (cases[c] for c in args.cases.split(",")):
        out_stem = os.path.join(work, case.replace(" ", "_").replace("-", "_"))
        log = run_mbdyn(args.mbdyn, os.path.join(reduce_dir, mbd), out_stem)
        for warning in ("not diagonal", "not symmetric"):
            if warning in log:
                print(f"{case}: MBDyn warns '{warning}':\n" +
                      "\n".join(line for line in log.splitlines() if warning in line))
                ok = False
        found = mbdyn_frequencies(out_stem + "_0.m")
        ok = compare(case, found, reference, rigid, args.tolerance, table) and ok
    print("\n".join(table))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
