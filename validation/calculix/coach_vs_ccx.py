#!/usr/bin/env python3
"""carbody against CalculiX 2.20 on the SAME deck of the ICF coach or of the shell box:
time, memory and frequencies of both codes on one mesh.

--model box: the closed 24 x 3 x 3 m steel box of 5 mm MITC4/S4 shells of tools/bench/run_ladder.py
(shells only: the deck is exact, no export approximation) instead of the coach, whose beams on shell
nodes CalculiX joins too stiffly (validation/README.md, junction_study.py).

Steps (every command is echoed to stderr):
  1. carbody mesh coach --size H --out DIR                  -> DIR/coach.yaml (free-free coach;
         --suspended: DIR/coach_suspended.yaml, on its secondary suspension springs)
  2. carbody export DIR/coach.yaml --format inp --out DIR/deck.inp --modes 1
         (the deck; approximations on stderr and as ** comments, include/carbody/io/inp_writer.hpp)
  3. carbody solve DIR/deck.inp --fmax F --max-modes 100000 --out DIR/carbody   (timed)
         N = sturm_count of DIR/carbody/summary.json: every mode of the deck below F, rigid included
  4. carbody export ... --modes N      (the same deck, *FREQUENCY N)
  5. ccx -i deck (in DIR, timed)       -> DIR/deck.dat, eigenvalue table parsed as in run.sh
--modes N (a count request, what a CalculiX `*FREQUENCY N` user asks): steps 3 and 4 become one
deck, exported with --modes N, which both codes solve as written (`carbody solve DIR/deck.inp
--out DIR/carbody`, no option: the deck's *FREQUENCY N is the request, the N lowest modes).
--ccx-element S8R (shells-only decks, e.g. --model box): step 5 runs ccx on the deck rewritten by
quadratic_shells.py as S8R/S6 on the same element layout (one mid-side node per edge), CalculiX's
accurate shell: its S4 expands into one C3D8I brick through the thickness, too stiff in bending at
car-body h / t; carbody still solves the S4 deck, or, with --same-deck (and --modes), the S8R deck
itself (its .inp reader splits each S8R/S6 at the mid-side nodes into four of its facets).
Both timed runs go through `/usr/bin/time -v` (wall clock, peak RSS) with the same thread count:
OMP_NUM_THREADS and OPENBLAS_NUM_THREADS for both; for ccx also CCX_NPROC_STIFFNESS,
CCX_NPROC_EQUATION_SOLVER, CCX_NPROC_RESULTS and NUMBER_OF_CPUS (the thread variables the
ccx 2.20 binary reads: `strings /usr/bin/ccx | grep -E 'CCX_NPROC|OMP_|NUMBER_OF_CPUS'`; the
Debian build factorises with SPOOLES).

Modes are compared by order after the rigid modes of both codes (carbody's rigid_modes.expected,
6 for the free-free coach; CalculiX returns them too, near 0 Hz): f_ccx against f_carbody,
difference = (f_carbody - f_ccx) / f_ccx. Prints a Markdown table; exit 1 when a flexible mode
differs by more than --tolerance (default 1 %).

usage: validation/calculix/coach_vs_ccx.py --size 0.5 [--model coach|box] [--carbody build/carbody]
       [--fmax 25 | --modes N] [--threads 2] [--work DIR] [--tolerance 0.01] [--suspended]
       [--ccx-element S4|S8R] [--same-deck]
"""
import argparse
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))


def run(command, cwd=None, env=None, timed=None):
    """Runs `command` (list); with `timed` = path, under /usr/bin/time -v writing to that path."""
    if timed:
        command = ["/usr/bin/time", "-v", "-o", timed] + command
    print("+ " + " ".join(shlex.quote(c) for c in command), file=sys.stderr, flush=True)
    result = subprocess.run(command, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if result.returncode != 0:
        sys.stderr.write(result.stdout[-4000:] + result.stderr[-4000:])
        sys.exit(f"coach_vs_ccx: command failed with exit code {result.returncode}")
    return result


def time_report(path):
    """(wall seconds, peak RSS bytes) from a `/usr/bin/time -v` report."""
    text = open(path).read()
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", text).group(1)
    seconds = 0.0
    for part in wall.split(":"):
        seconds = 60.0 * seconds + float(part)
    rss_kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1))
    return seconds, 1024.0 * rss_kb


def ccx_frequencies(path):
    """Cycles/time column of the last EIGENVALUE OUTPUT table of a ccx .dat file (also used by run.sh)."""
    lines = open(path).read().splitlines()
    starts = [i for i, l in enumerate(lines) if "E I G E N V A L U E   O U T P U T" in l]
    if not starts:
        sys.exit(f"coach_vs_ccx: no eigenvalue table in {path}")
    values = []
    for line in lines[starts[-1] + 1:]:
        fields = line.split()
        if len(fields) == 5 and re.fullmatch(r"\d+", fields[0]):
            values.append(float(fields[3]))
        elif values and not line.strip():
            break
    return values


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=float, required=True, help="element size h [m]")
    parser.add_argument("--model", choices=["coach", "box"], default="coach")
    parser.add_argument("--carbody", default=os.path.join(ROOT, "build", "carbody"))
    parser.add_argument("--params", default=os.path.join(ROOT, "meshes", "icf_coach", "coach_params.yaml"))
    parser.add_argument("--fmax", type=float, default=None, help="band [Hz] (default 25 for the coach, 6 for the box)")
    parser.add_argument("--modes", type=int, default=None,
                        help="the N lowest modes (the deck's *FREQUENCY N) instead of the band below --fmax")
    parser.add_argument("--threads", type=int, default=2, help="threads for both codes (default 2)")
    parser.add_argument("--work", help="work directory (kept; default: a new temporary directory)")
    parser.add_argument("--tolerance", type=float, default=0.01, help="relative, flexible modes (default 0.01)")
    parser.add_argument("--suspended", action="store_true",
                        help="the coach on its secondary suspension (coach_suspended.yaml: springs to ground, no rigid modes)")
    parser.add_argument("--ccx-element", choices=["S4", "S8R"], default="S4",
                        help="CalculiX's shell: the deck's S4 (default), or S8R on the same layout (quadratic_shells.py)")
    parser.add_argument("--same-deck", action="store_true",
                        help="with --ccx-element S8R and --modes: carbody solves the S8R deck too (its reader "
                             "splits each S8R/S6 into four of its facets), so both codes read one file")
    args = parser.parse_args()
    if args.same_deck and (args.ccx_element != "S8R" or not args.modes):
        parser.error("--same-deck needs --ccx-element S8R and --modes N")

    work = os.path.abspath(args.work or tempfile.mkdtemp(prefix=f"coach_vs_ccx_{args.size:g}_"))
    os.makedirs(work, exist_ok=True)
    carbody = os.path.abspath(args.carbody)
    deck = os.path.join(work, "deck.inp")
    threads = str(args.threads)
    env = dict(os.environ, OMP_NUM_THREADS=threads, OPENBLAS_NUM_THREADS=threads)
    ccx_env = dict(env, CCX_NPROC_STIFFNESS=threads, CCX_NPROC_EQUATION_SOLVER=threads, CCX_NPROC_RESULTS=threads,
                   NUMBER_OF_CPUS=threads)
    load_before = os.getloadavg()

    if args.fmax is None:
        args.fmax = 25.0 if args.model == "coach" else 6.0
    if args.model == "coach":
        run([carbody, "mesh", "coach", "--params", os.path.abspath(args.params), "--size", f"{args.size:g}",
             "--out", work], cwd=ROOT)
        model = "coach_suspended.yaml" if args.suspended else "coach.yaml"
    else:
        sys.path.insert(0, os.path.join(ROOT, "tools", "bench"))
        import run_ladder  # the box geometry and model file of the benchmark ladder
        with open(os.path.join(work, "box.geo"), "w") as f:
            f.write(run_ladder.GEO.format(length=24.0, width=3.0, size=args.size))
        run(["gmsh", "-2", os.path.join(work, "box.geo"), "-o", os.path.join(work, "box.msh"), "-v", "1"])
        model = "box.yaml"
        with open(os.path.join(work, model), "w") as f:
            f.write(run_ladder.MODEL.format(fmax=args.fmax))
    export = [carbody, "export", os.path.join(work, model), "--format", "inp", "--out", deck, "-q"]
    if args.modes:
        notes = run(export + ["--modes", str(args.modes)]).stderr
        solved = deck
        if args.same_deck:
            solved = os.path.join(work, "deck_s8r.inp")
            run([sys.executable, os.path.join(HERE, "quadratic_shells.py"), deck, solved])
        run([carbody, "solve", solved, "--out", os.path.join(work, "carbody"), "-q"], env=env,
            timed=os.path.join(work, "carbody.time"))
        summary = json.load(open(os.path.join(work, "carbody", "summary.json")))
        n_modes = len(summary["frequencies_hz"])
    else:
        notes = run(export + ["--modes", "1"]).stderr
        run([carbody, "solve", deck, "--fmax", f"{args.fmax:g}", "--max-modes", "100000", "--out",
             os.path.join(work, "carbody"), "-q"], env=env, timed=os.path.join(work, "carbody.time"))
        summary = json.load(open(os.path.join(work, "carbody", "summary.json")))
        n_modes = int(summary["sturm_count"])
        run(export + ["--modes", str(n_modes)])
    ccx_job = "deck"
    if args.ccx_element == "S8R":
        ccx_job = "deck_s8r"
        if not args.same_deck:
            run([sys.executable, os.path.join(HERE, "quadratic_shells.py"), deck,
                 os.path.join(work, ccx_job + ".inp")])
    ccx_run = run(["ccx", "-i", ccx_job], cwd=work, env=ccx_env, timed=os.path.join(work, "ccx.time"))
    open(os.path.join(work, "ccx.log"), "w").write(ccx_run.stdout + ccx_run.stderr)
    ccx_threads = sorted({l.strip() for l in ccx_run.stdout.splitlines() if "cpu(s)" in l})
    load_after = os.getloadavg()

    f_carbody = summary["frequencies_hz"]
    f_ccx = ccx_frequencies(os.path.join(work, ccx_job + ".dat"))
    n_rigid = int(summary["rigid_modes"]["expected"])
    carbody_wall, carbody_rss = time_report(os.path.join(work, "carbody.time"))
    ccx_wall, ccx_rss = time_report(os.path.join(work, "ccx.time"))
    version = subprocess.run(["ccx", "-v"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True).stdout
    version = next((l.strip() for l in version.splitlines() if "ersion" in l), "ccx")

    title = f"ICF coach ({model})" if args.model == "coach" else "shell box 24 x 3 x 3 m, 5 mm"
    if args.same_deck:
        print(f"## {title}, S4 layout h = {args.size:g} m as S8R: carbody and CalculiX on the same S8R deck\n")
    elif args.ccx_element == "S8R":
        print(f"## {title} h = {args.size:g} m: carbody (S4 deck) vs CalculiX S8R on the same element layout\n")
    else:
        print(f"## {title} h = {args.size:g} m: carbody vs CalculiX on the same deck\n")
    asked = (f"the {n_modes} lowest modes (*FREQUENCY {args.modes}), {n_rigid} rigid" if args.modes else
             f"{n_modes} modes below {args.fmax:g} Hz (carbody Sturm count, {n_rigid} rigid)")
    if args.same_deck:
        print(f"- deck (both codes): {os.path.join(work, 'deck_s8r.inp')}; carbody splits each S8R/S6 into four "
              f"of its facets: {summary['n_nodes']} nodes with the added centres, {summary['n_dofs']} equations; "
              f"{asked}")
    else:
        print(f"- deck: {deck}: {summary['n_nodes']} nodes, {summary['n_dofs']} carbody equations; {asked}")
    if args.ccx_element == "S8R":
        print(f"- CalculiX deck: {os.path.join(work, ccx_job + '.inp')}, the deck's shells as S8R/S6 "
              f"(quadratic_shells.py: a mid-side node on every edge; ccx expands S8R into C3D20R)")
    print(f"- CalculiX: {version}; threads {threads} for both codes (ccx: {'; '.join(ccx_threads)})")
    print(f"- machine load (1/5/15 min) before {load_before[0]:.2f}/{load_before[1]:.2f}/{load_before[2]:.2f}, "
          f"after {load_after[0]:.2f}/{load_after[1]:.2f}/{load_after[2]:.2f} on {os.cpu_count()} cores")
    approximations = [l.split("approximation: ", 1)[1] for l in notes.splitlines() if "approximation: " in l]
    print(f"- export approximations ({len(approximations)}): both codes solve the deck as written")
    for note in approximations:
        print(f"  - {note}")
    print()
    print("| code | wall [s] | peak RSS [MB] |")
    print("|---|---:|---:|")
    print(f"| carbody solve | {carbody_wall:.2f} | {carbody_rss / 1e6:.0f} |")
    print(f"| ccx | {ccx_wall:.2f} | {ccx_rss / 1e6:.0f} |")
    phases = ", ".join(f"{k} {v:.1f}" for k, v in summary.get("timings", {}).items())
    print(f"\ncarbody: {summary.get('n_operator_applications', '?')} operator applications; phases [s]: {phases}")
    print(f"\nspeed-up (ccx wall / carbody wall): {ccx_wall / carbody_wall:.2f}; "
          f"memory ratio (ccx / carbody): {ccx_rss / carbody_rss:.2f}\n")

    if n_rigid:
        print(f"rigid modes: carbody {', '.join(f'{f:.2e}' for f in f_carbody[:n_rigid])} Hz; "
              f"ccx {', '.join(f'{f:.2e}' for f in f_ccx[:n_rigid])} Hz\n")
    print("| mode | f_carbody [Hz] | f_ccx [Hz] | difference |")
    print("|---:|---:|---:|---:|")
    flexible_carbody, flexible_ccx = f_carbody[n_rigid:], f_ccx[n_rigid:]
    n = min(len(flexible_carbody), len(flexible_ccx))
    worst = 0.0
    for i in range(n):
        difference = (flexible_carbody[i] - flexible_ccx[i]) / flexible_ccx[i]
        worst = max(worst, abs(difference))
        print(f"| {n_rigid + i + 1} | {flexible_carbody[i]:.4f} | {flexible_ccx[i]:.4f} | {100 * difference:+.3f} % |")
    print(f"\n{n} flexible modes compared (carbody {len(f_carbody)} modes, ccx {len(f_ccx)}); "
          f"largest difference {100 * worst:.3f} % (tolerance {100 * args.tolerance:g} %); work directory {work}")
    return 0 if n > 0 and worst <= args.tolerance else 1


if __name__ == "__main__":
    sys.exit(main())
