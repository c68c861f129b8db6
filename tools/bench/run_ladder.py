#!/usr/bin/python3
"""Benchmark ladder: the default ICF coach (`carbody mesh coach --size H`, free-free, all
modes up to the model's fmax = 25 Hz) or a closed steel shell box (24 x 3 x 3 m, 5 mm, free-free,
meshed by Gmsh with quads), at decreasing element size, with the Sturm certificate.

For every size it runs build/solver_bench (tools/bench/solver_bench.cpp) under /usr/bin/time -v and
records the phases (read, dofs, assemble, factorize, lanczos, sturm, post, output), the peak RSS, the
node/DOF/mode counts, the slices, and one reference CHOLMOD factorisation of the same K - sigma M
measured in the same process. --extra adds runs of other solver variants (before/after comparison). Writes a Markdown report (default validation/benchmarks/<model>_ladder.md) with the
machine it ran on, and the raw JSON lines next to it (<model>_ladder.jsonl).

usage: tools/bench/run_ladder.py [--model coach|box] [--sizes 0.2,0.1] [--fmax HZ] [--extra 0.1:spectra]
                                [--own-ref] [--out FILE]
Variants: default (ModalOptions defaults: sliced above 90 modes, block Krylov-Schur with 8-vector
blocks), single (slicing off: the single-shift solver), spectra (Spectra's single-vector Lanczos,
the solver before session 3 on the single shift), block4 / block8 / block16 (block size).
--own-ref: no separate reference factorisation; the solve's own CHOLMOD factorisation of
K - sigma0 M (analysis + numeric) is the reference (saves two factorisations at millions of DOF).
A benchmark, not a test: run it on an otherwise idle machine (check `uptime`).
"""
import argparse
import json
import os
import platform
import re
import subprocess
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BENCH = os.path.join(ROOT, "build", "solver_bench")
CARBODY = os.path.join(ROOT, "build", "carbody")

GEO = """// Closed box {length} x {width} x {width} m, shells on its six faces (tools/bench/run_ladder.py).
SetFactory("OpenCASCADE");
Box(1) = {{0, 0, 0, {length}, {width}, {width}}};
s[] = Boundary{{ Volume{{1}}; }};
Delete {{ Volume{{1}}; }}
Physical Surface("box") = {{s[]}};
Mesh.MeshSizeMax = {size};
Mesh.MeshSizeMin = {size};
Mesh.Algorithm = 6;
Mesh.RecombineAll = 1;
"""

MODEL = """# Benchmark model (tools/bench/run_ladder.py): closed steel box, 5 mm shells, free-free.
mesh: box.msh
materials:
  steel: {{E: 2.1e11, nu: 0.3, rho: 7850}}
shells:
  - {{group: box, material: steel, thickness: 0.005}}
analysis:
  fmax: {fmax}
  max_modes: 2000
  mass: consistent
"""


def machine():
    cpu = "?"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    with open("/proc/meminfo") as f:
        mem_kb = int(f.readline().split()[1])
    return f"{cpu}, {os.cpu_count()} cores, {mem_kb / 2**20:.0f} GiB RAM, {platform.platform()}"


VARIANTS = {"default": [], "single": ["--single"], "spectra": ["--spectra"], "block4": ["--block", "4"],
            "block8": ["--block", "8"], "block16": ["--block", "16"]}


def run_bench(model, variant, out, fmax, own_ref):
    command = ["/usr/bin/time", "-v", BENCH, model, "--out", out] + VARIANTS[variant]
    if fmax:
        command += ["--fmax", str(fmax)]
    if own_ref:
        command += ["--no-ref"]
    start = time.time()
    run = subprocess.run(command, capture_output=True, text=True)
    wall = time.time() - start
    if run.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed ({run.returncode}):\n{run.stderr[-3000:]}")
    match = re.search(r"Maximum resident set size \(kbytes\): (\d+)", run.stderr)
    record = json.loads(run.stdout.strip().splitlines()[-1])
    record["process_wall_s"] = wall
    record["time_v_peak_rss_gb"] = int(match.group(1)) * 1024 / 1e9 if match else float("nan")  # KiB -> GB
    record["load_before"] = os.getloadavg()[0]
    return record


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", choices=["coach", "box"], default="coach")
    parser.add_argument("--sizes", default="0.2,0.1", help="element sizes [m]")
    parser.add_argument("--fmax", type=float, default=None,
                        help="band limit [Hz] (default: the coach model's 25 Hz, 16 Hz for the box)")
    parser.add_argument("--own-ref", action="store_true",
                        help="use the solve's own CHOLMOD factorisation as the reference")
    parser.add_argument("--extra", default="",
                        help="extra runs SIZE:VARIANT,... with VARIANT single (slicing off), spectra, block8, block16")
    parser.add_argument("--out", default=None,
                        help="Markdown report (default validation/benchmarks/<model>_ladder.md; raw JSON lines next to it)")
    args = parser.parse_args()
    if args.fmax is None and args.model == "box":
        args.fmax = 16.0
    if args.out is None:
        args.out = os.path.join(ROOT, "validation", "benchmarks", f"{args.model}_ladder.md")
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    extra = {}
    for item in [x for x in args.extra.split(",") if x]:
        size, variant = item.split(":")
        extra.setdefault(float(size), []).append(variant)
    records = []
    with tempfile.TemporaryDirectory() as work:
        for size in [float(s) for s in args.sizes.split(",")]:
            case = os.path.join(work, f"{args.model}_{size:g}")
            os.makedirs(case)
            mesh_start = time.time()
            if args.model == "coach":
                subprocess.run([CARBODY, "mesh", "coach", "--size", str(size), "--out", case, "--binary"],
                               check=True, capture_output=True)
                model = os.path.join(case, "coach.yaml")
            else:
                with open(os.path.join(case, "box.geo"), "w") as f:
                    f.write(GEO.format(length=24.0, width=3.0, size=size))
                # Meshed here (not in the model's read phase): gmsh -2, quads recombined.
                subprocess.run(["gmsh", "-2", os.path.join(case, "box.geo"), "-o", os.path.join(case, "box.msh"),
                                "-v", "1"], check=True, capture_output=True)
                model = os.path.join(case, "box.yaml")
                with open(model, "w") as f:
                    f.write(MODEL.format(fmax=args.fmax))
            print(f"size {size:g} m: meshed in {time.time() - mesh_start:.1f} s", flush=True)
            for variant in ["default"] + extra.get(size, []):
                print(f"size {size:g} m, {variant}, load {os.getloadavg()[0]:.1f}", flush=True)
                r = run_bench(model, variant, os.path.join(case, "out_" + variant), args.fmax, args.own_ref)
                r["size_m"] = size
                r["variant"] = variant
                records.append(r)
                print(f"  {r['nodes']} nodes, {r['dofs']} DOFs, {r['modes']} modes, {r['status']}, solve "
                      f"{r['solve_s']:.1f} s, ref factorisation {r['ref_factorize_s']:.2f} s, "
                      f"{len(r['slices'])} slice(s), peak {r['time_v_peak_rss_gb']:.2f} GB", flush=True)

    phases = ["read_s", "dofs_s", "assemble_s", "factorize_s", "lanczos_s", "sturm_s", "verification_s", "post_s",
              "output_s"]
    command = (f"`tools/bench/run_ladder.py --model {args.model} --sizes {args.sizes}"
               + (f" --fmax {args.fmax:g}" if args.fmax else "") + (f" --extra {args.extra}" if args.extra else "")
               + (" --own-ref" if args.own_ref else "") + "`")
    if args.model == "coach":
        model_text = ("Model: the default ICF coach (`carbody mesh coach --size h`: MITC4/DKT shells, beams, "
                      "7 equipment items on mounts), consistent mass, free-free, all modes up to 25 Hz with the "
                      "Sturm certificate.")
    else:
        model_text = (f"Model: closed steel box 24 x 3 x 3 m, 5 mm shells (MITC4 quads, Gmsh size h), consistent "
                      f"mass, free-free, all modes up to {args.fmax:g} Hz with the Sturm certificate.")
    reference_text = ("ref = the solve's own CHOLMOD analysis + factorisation of K - sigma0 M (--own-ref)"
                      if args.own_ref else
                      "ref = one more CHOLMOD LL^T factorisation of K - sigma0 M (numeric, analysis reused) in "
                      "the same process")
    lines = [
        "# Solver benchmarks (tools/bench/run_ladder.py)", "",
        f"Machine: {machine()}. Run {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, command {command}.",
        "Timings are wall-clock seconds; the 1-minute load average before each run is given.", "",
        model_text + " Phases as in `carbody solve` (solver_bench.cpp): factorize = every factorisation used as "
        "an operator (CHOLMOD at sigma0 < 0, MUMPS LDL^T at each slice boundary, whose inertia is that "
        "boundary's count), sturm = count-only factorisations (MUMPS at fmax, factors discarded), verification = "
        "the acceptance checks of the computed pairs (shift-invert residuals by block solves, K residuals). "
        + reference_text + "; solve = wall time of the whole band solve (solve_modal_band: all "
        "factorisations, Lanczos runs, counts, residual checks); solve/ref = solve / ref; peak RSS from "
        "/usr/bin/time -v (whole process).", "",
        "| h [m] | nodes | DOFs | modes | solver | slices | status | " + " | ".join(p[:-2] for p in phases)
        + " | solve | ref | solve/ref | assemble % | wall | peak RSS [GB] | load |",
        "|" + "---|" * (len(phases) + 14),
    ]
    for r in records:
        total = sum(r[p] for p in phases)
        lines.append(
            f"| {r['size_m']:g} | {r['nodes']} | {r['dofs']} | {r['modes']} | "
            f"{r['variant']} | {len(r['slices'])} | {r['status']} | "
            + " | ".join(f"{r[p]:.2f}" for p in phases)
            + f" | {r['solve_s']:.1f} | {r['ref_factorize_s']:.2f} | {r['solve_s'] / r['ref_factorize_s']:.1f} | "
            f"{100 * r['assemble_s'] / total:.1f} | {r['process_wall_s']:.0f} s | {r['time_v_peak_rss_gb']:.2f} | "
            f"{r['load_before']:.1f} |")
    default_runs = [r for r in records if r["variant"] == "default"]
    if len(default_runs) >= 2:
        import math
        a, b = default_runs[0], default_runs[-1]
        exponent = lambda key: math.log(b[key] / a[key]) / math.log(b["dofs"] / a["dofs"])
        lines += ["", f"Cost growth from {a['dofs']} to {b['dofs']} DOFs (default runs, fitted end to end): "
                      f"solve ~ DOF^{exponent('solve_s'):.2f}, factorisation ~ DOF^{exponent('factorize_s'):.2f}, "
                      f"Lanczos ~ DOF^{exponent('lanczos_s'):.2f}, whole run ~ DOF^{exponent('process_wall_s'):.2f}."]
    lines += ["", "Slices of each run (lower-upper [Hz]: modes, Lanczos runs, factorisation s, Lanczos s):", ""]
    for r in records:
        parts = [f"{s['lower_hz']:.2f}-{s['upper_hz']:.2f}: {s['modes']}, {s['runs']}, {s['factorize_s']:.1f}, "
                 f"{s['lanczos_s']:.1f}" for s in r["slices"]]
        lines.append(f"- h = {r['size_m']:g} m, {r['variant']}: " + "; ".join(parts))
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.splitext(args.out)[0] + ".jsonl", "w") as f:
        for r in records:
            f.write(json.dumps(r) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
