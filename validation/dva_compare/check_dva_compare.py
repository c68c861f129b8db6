#!/usr/bin/env python3
"""`carbody compare` on the DVA before/after of the default coach.

Runs, in WORK:
  carbody solve   meshes/icf_coach/coach.yaml --out before      (mounts as designed)
  carbody dva     meshes/icf_coach/coach.yaml --out dva          (writes dva/coach_tuned.yaml)
  carbody solve   dva/coach_tuned.yaml        --out after        (every item on its optimum mount)
  carbody compare before after  --out compare                    (the DVA before/after)
  carbody compare before before --out identity                   (a result with itself)
and checks:
  - identity: the mass-weighted MAC of a result with itself is the identity matrix (the modes are
    M-orthonormal: reference exact, tolerance 1e-6) and every mode pairs with itself;
  - before/after: the same mesh and mass, so the MAC is mass-weighted; the first vertical bending
    of `before` pairs with a mode of `after` labelled vertical bending (a bending branch of the
    tuned model); the pairs with their frequency shifts, and every bending branch of `after` with
    its MAC against the body's bending, are printed (Markdown, for validation/README.md).
Exit 0 pass, 1 fail.

  validation/dva_compare/check_dva_compare.py --carbody build/carbody [--work DIR]
"""
import argparse
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def run(args):
    result = subprocess.run(args, capture_output=True, text=True)
    if result.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed (exit {result.returncode}):\n"
                         f"{result.stderr[-3000:]}")
    return result.stdout


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--carbody", required=True)
    parser.add_argument("--model", default=os.path.join(ROOT, "meshes", "icf_coach", "coach.yaml"))
    parser.add_argument("--work", default="dva_compare")
    args = parser.parse_args()
    work = os.path.abspath(args.work)
    os.makedirs(work, exist_ok=True)
    d = {name: os.path.join(work, name) for name in
         ("before", "dva", "after", "compare", "identity")}
    stem = os.path.splitext(os.path.basename(args.model))[0]
    run([args.carbody, "solve", args.model, "--out", d["before"], "-q"])
    run([args.carbody, "dva", args.model, "--out", d["dva"], "-q"])
    run([args.carbody, "solve", os.path.join(d["dva"], stem + "_tuned.yaml"), "--out", d["after"],
         "-q"])
    run([args.carbody, "compare", d["before"], d["before"], "--out", d["identity"], "-q"])
    run([args.carbody, "compare", d["before"], d["after"], "--out", d["compare"], "-q"])

    ok = True
    identity = json.load(open(os.path.join(d["identity"], "compare.json")))
    mac = read_rows(os.path.join(d["identity"], "mac.csv"))
    worst = 0.0
    for row in mac:
        i = int(row["mode_a"])
        for key, value in row.items():
            if key.startswith("b"):
                worst = max(worst, abs(float(value) - (1.0 if int(key[1:]) == i else 0.0)))
    self_pairs = read_rows(os.path.join(d["identity"], "compare.csv"))
    all_self = all(p["mode_a"] == p["mode_b"] for p in self_pairs)
    identity_ok = (worst <= 1e-6 and all_self and len(self_pairs) == len(mac) and
                   identity["mac_weighting"] == "mass")
    ok &= identity_ok
    print(f"identity: weighting {identity['mac_weighting']}, {len(mac)} x {len(mac)} MAC, "
          f"max |MAC - I| = {worst:.1e} (tolerance 1e-6), every mode paired with itself: {all_self}: "
          f"{'PASS' if identity_ok else 'FAIL'}")

    summary = json.load(open(os.path.join(d["compare"], "compare.json")))
    dva = json.load(open(os.path.join(d["dva"], "dva.json")))
    pairs = read_rows(os.path.join(d["compare"], "compare.csv"))
    print(f"before/after: weighting {summary['mac_weighting']}, {len(pairs)} pairs; DVA target: "
          f"{dva.get('target', {})}")
    print("\n| before mode | label | f before [Hz] | after mode | label | f after [Hz] | change [%] "
          "| MAC | flags |")
    print("|---:|---|---:|---:|---|---:|---:|---:|---|")
    for p in pairs:
        flags = ", ".join(k for k in ("swapped", "veering") if p[k] in ("1", "true", "True"))
        print(f"| {p['mode_a']} | {p['label_a']} | {float(p['frequency_a_hz']):.3f} | {p['mode_b']} "
              f"| {p['label_b']} | {float(p['frequency_b_hz']):.3f} "
              f"| {float(p['frequency_change_percent']):+.2f} | {float(p['mac']):.3f} | {flags} |")
    # The bending branches: the tuned model's modes labelled "vertical bending" (the bending mode
    # coupled with the items, in and out of phase), with their MAC against the body's own bending.
    before = json.load(open(os.path.join(d["before"], "summary.json")))
    after = json.load(open(os.path.join(d["after"], "summary.json")))
    bending_a = next(i for i, e in enumerate(before["labels"]) if e["label"] == "1st vertical bending")
    mac_row = next(r for r in read_rows(os.path.join(d["compare"], "mac.csv"))
                   if int(r["mode_a"]) == bending_a + 1)
    f_a = before["frequencies_hz"][bending_a]
    print(f"\nbending branches: 'after' modes labelled vertical bending, against 'before' mode "
          f"{bending_a + 1} (1st vertical bending, {f_a:.3f} Hz)\n")
    print("| after mode | label | f [Hz] | change [%] | MAC |")
    print("|---:|---|---:|---:|---:|")
    for j, (f, entry) in enumerate(zip(after["frequencies_hz"], after["labels"])):
        if "vertical bending" not in entry["label"]:
            continue
        print(f"| {j + 1} | {entry['label']} ({entry['fraction']:.2f}) | {f:.3f} "
              f"| {100.0 * (f - f_a) / f_a:+.2f} | {float(mac_row['b' + str(j + 1)]):.3f} |")
    paired = next((p for p in pairs if int(p["mode_a"]) == bending_a + 1), None)
    bending_ok = (summary["mac_weighting"] == "mass" and paired is not None and
                  "vertical bending" in paired["label_b"])
    ok &= bending_ok
    print(f"\nthe 1st vertical bending pairs with 'after' mode "
          f"{paired['mode_b'] if paired else '-'} (mass-weighted MAC "
          f"{float(paired['mac']) if paired else float('nan'):.3f}), a bending branch: "
          f"{'PASS' if bending_ok else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
