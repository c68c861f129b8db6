#!/usr/bin/env python3
"""Runs carbody over third-party Nastran / MYSTRAN normal-modes decks with published results.

The decks are not in the repository: manifest.json (beside this script) names, per case, the
source repository, commit and paths of the deck files and of the published results (f06, or
MYSTRAN's archived .arc output), and lists the frequencies of the first REAL EIGENVALUES table
(CYCLES column), every mode of it. Put each case's files in DIR/<case>/ (file names as in the
source) and run

    validation/nastran_suite/run.py DIR [--carbody build/carbody] [--timeout 120]
    (or CARBODY_NASTRAN_SUITE=DIR validation/nastran_suite/run.py)

The folders can be assembled from git clones of the source repositories (any layout of
ROOT/<owner>+<name>/repo, ROOT/<owner>/<name> or ROOT/<name>; the manifest's commits must be
in them; a file's `local_name`, when given, is its name in the folder: NASTRAN-95's .inp decks
become .dat, .inp being Abaqus to carbody):

    validation/nastran_suite/run.py DIR --assemble-from ROOT

and the manifest's frequencies checked against the published files with

    validation/nastran_suite/run.py --verify-references ROOT

Each deck is solved by `carbody solve DECK --out OUT` and no other option. The outcome is one of
solved (exit 0), rejected (exit 2: bad or unsupported input, message naming file, line, card),
status (exit 3: a numerical outcome with a status), crashed (any other exit or a signal) or hung
(the timeout). For solved decks the elastic modes are compared in order, mode by mode: the
reference's first `rigid_modes` entries and carbody's modes below 1e-3 of the first elastic
reference frequency are left out; a case with `vectors` N compares the first N (the published
table lists every root of a tridiagonal EIGR method, the deck asks for N eigenvectors). Prints the
counts and two Markdown tables (outcomes; modes).

The manifest's `expect` says what the deck is known to give: solved (every mode within
`tolerance`), shell_listed (the fundamental within `tolerance`, the higher modes listed),
rejected (exit 2), and, listed without a gate, known_difference / known_wrong / known_request /
reduced / not_comparable with the reason in `note`. Exits 1 when a deck crashes or hangs, or its
outcome differs from `expect` for solved, shell_listed or rejected.
"""
import argparse
import hashlib
import io
import json
import os
import subprocess
import sys
import tempfile
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
GATED = ("solved", "shell_listed", "rejected")


def run_case(carbody, deck, out, timeout):
    """(outcome, exit code, first error line, summary or None)."""
    try:
        run = subprocess.run([carbody, "solve", deck, "--out", out], capture_output=True, text=True,
                             timeout=timeout)
    except subprocess.TimeoutExpired:
        return "hung", None, f"no result after {timeout} s", None
    message = ""
    for line in run.stderr.splitlines():
        if "error" in line or "status:" in line or line.startswith("carbody: not_converged") or \
                line.startswith("carbody: rigid_mode_mismatch"):
            message = line.strip()
    if run.returncode == 0 or run.returncode == 3:
        summary_path = os.path.join(out, "summary.json")
        summary = None
        if os.path.exists(summary_path):
            with open(summary_path) as f:
                summary = json.load(f)
        outcome = "solved" if run.returncode == 0 else "status"
        if summary is not None and run.returncode == 3:
            message = f"{summary.get('status')}: {summary.get('message', '')}"[:300]
        return outcome, run.returncode, message, summary
    if run.returncode == 2:
        return "rejected", 2, message, None
    return "crashed", run.returncode, (run.stderr.strip().splitlines() or [""])[-1][:300], None


def clone_of(root, repo):
    owner, name = repo.split("/")
    for candidate in (os.path.join(root, f"{owner}+{name}", "repo"),
                      os.path.join(root, owner, name), os.path.join(root, name)):
        if os.path.isdir(candidate):
            return candidate
    sys.exit(f"run.py: no clone of {repo} under {root}")


BLOBS = {}


def repository_file(clone, commit, path_and_member):
    """The bytes of PATH at COMMIT, or of MEMBER of the zip PATH for 'PATH:MEMBER'."""
    path, member = (path_and_member.split(":", 1) + [None])[:2]
    key = (clone, commit, path)
    if key not in BLOBS:
        BLOBS[key] = subprocess.run(["git", "-C", clone, "show", f"{commit}:{path}"],
                                    capture_output=True, check=True).stdout
    data = BLOBS[key]
    if member:
        with zipfile.ZipFile(io.BytesIO(data)) as archive:
            data = archive.read(member)
    return data


def first_eigenvalue_table(text):
    """CYCLES of the first REAL EIGENVALUES table of an f06 (or MYSTRAN .arc / NASTRAN-95 .out)."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if "R E A L   E I G E N V A L U E S" not in line:
            continue
        cycles = []
        for row in lines[i + 1:i + 400]:
            fields = row.split()
            if len(fields) == 7 and fields[0].isdigit() and fields[1].isdigit():
                cycles.append(float(fields[4]))
            elif cycles:
                break
        return i + 1, cycles
    return None, []


def verify_references(cases, root):
    """Re-reads every published table from the clones; True when all equal the manifest's."""
    ok = True
    for case in cases:
        source = case["source"]
        clone = clone_of(root, source["repo"])
        text = repository_file(clone, source["commit"], case["results"]["path"]).decode("latin-1")
        line, cycles = first_eigenvalue_table(text)
        same = cycles == case["reference_hz"] and line == case["results"]["table_line"]
        ok = ok and same
        print(f"{case['case']}: table at line {line}, {len(cycles)} modes, "
              f"{'as in the manifest' if same else 'DIFFERS from the manifest'}")
    return ok


def assemble(cases, decks, root):
    """Writes DIR/<case>/<file> from git clones under `root`, checking each file's sha256."""
    for case in cases:
        source = case["source"]
        clone = clone_of(root, source["repo"])
        folder = os.path.join(decks, case["case"])
        os.makedirs(folder, exist_ok=True)
        for entry in source["files"]:
            member = (entry["path"].split(":", 1) + [None])[1]
            path = entry["path"].split(":", 1)[0]
            data = repository_file(clone, source["commit"], entry["path"])
            if hashlib.sha256(data).hexdigest() != entry["sha256"]:
                sys.exit(f"run.py: {entry['path']} of {source['repo']} does not match its sha256")
            local = entry.get("local_name", os.path.basename(member or path))
            with open(os.path.join(folder, local), "wb") as f:
                f.write(data)


def elastic(reference, rigid, computed):
    ref = reference[rigid:]
    if not ref or computed is None:
        return ref, []
    threshold = 1e-3 * ref[0]
    return ref, [f for f in computed if f > threshold]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("decks", nargs="?", default=os.environ.get("CARBODY_NASTRAN_SUITE"),
                        help="directory with one folder per case (or $CARBODY_NASTRAN_SUITE)")
    parser.add_argument("--carbody", default=os.path.join(HERE, "../../build/carbody"))
    parser.add_argument("--timeout", type=float, default=120.0, help="seconds per deck")
    parser.add_argument("--manifest", default=os.path.join(HERE, "manifest.json"))
    parser.add_argument("--assemble-from", metavar="ROOT",
                        help="first write the deck folders from git clones under ROOT")
    parser.add_argument("--verify-references", metavar="ROOT",
                        help="only re-read the published tables from the clones under ROOT and "
                             "compare them with the manifest")
    args = parser.parse_args()
    with open(args.manifest) as f:
        cases = json.load(f)["cases"]
    if args.verify_references:
        return 0 if verify_references(cases, args.verify_references) else 1
    if args.decks and args.assemble_from:
        assemble(cases, args.decks, args.assemble_from)
    if not args.decks or not os.path.isdir(args.decks):
        sys.exit("run.py: give the deck directory (argument or CARBODY_NASTRAN_SUITE)")

    counts = {}
    failures = []
    outcome_rows = []
    mode_rows = []
    with tempfile.TemporaryDirectory() as work:
        for case in cases:
            name = case["case"]
            deck = os.path.join(args.decks, name, case["source"]["main_deck"])
            if not os.path.exists(deck):
                outcome_rows.append((name, case["solver"], "missing", "", f"no {deck}"))
                counts["missing"] = counts.get("missing", 0) + 1
                continue
            out = os.path.join(work, name)
            outcome, code, message, summary = run_case(args.carbody, deck, out, args.timeout)
            computed = summary["frequencies_hz"] if summary else None
            ref, got = elastic(case["reference_hz"], case["rigid_modes"], computed)
            if "vectors" in case:  # the table lists every root; the deck asks for the lowest N
                ref = ref[:case["vectors"]]
            tolerance = case["tolerance"]
            worst = None
            for i, r in enumerate(ref):
                c = got[i] if i < len(got) else None
                diff = None if c is None else (c - r) / r
                if diff is not None and (case["expect"] != "shell_listed" or i == 0):
                    worst = abs(diff) if worst is None else max(worst, abs(diff))
                if outcome in ("solved", "status"):
                    mode_rows.append((name, case["solver"], i + 1, r, c, diff))
            verdict = outcome
            within = None
            if outcome == "solved":
                within = worst is not None and len(got) >= (1 if case["expect"] == "shell_listed"
                                                             else len(ref)) \
                    and (tolerance is None or worst <= tolerance)
                verdict = "solved, agrees" if within else "solved, differs"
            counts[verdict] = counts.get(verdict, 0) + 1
            expected = case["expect"]
            if verdict in ("crashed", "hung"):
                failures.append(f"{name}: {verdict} ({message})")
            elif expected in ("solved", "shell_listed") and not within:
                failures.append(f"{name}: {verdict}, expected within {100 * tolerance:g} %")
            elif expected == "rejected" and verdict != "rejected":
                failures.append(f"{name}: {verdict}, expected a rejection")
            elif expected.startswith("known") and within:
                print(f"note: {name} is now within {100 * tolerance:g} % (manifest says "
                      f"{expected}): update the manifest")
            # The message without the program name and the deck folder.
            detail = message.replace("carbody: error: ", "").replace(
                os.path.join(args.decks, name) + "/", "")[:240] if outcome != "solved" else ""
            if outcome == "solved":
                detail = (f"largest difference {100 * worst:.3f} %" if worst is not None else
                          f"{len(got)} elastic mode(s) computed")
                if tolerance is not None and expected in ("solved", "shell_listed"):
                    detail += f" (gate {100 * tolerance:g} %" + (
                        ", fundamental)" if expected == "shell_listed" else ")")
            outcome_rows.append((name, case["solver"], verdict, expected, detail))

    print("counts: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) +
          f" (of {len(cases)} decks)\n")
    print("| deck | solver | outcome | expected | detail |")
    print("|---|---|---|---|---|")
    for row in outcome_rows:
        print("| " + " | ".join(str(x).replace("|", "/") for x in row) + " |")
    print("\n| deck | solver | mode | published [Hz] | carbody [Hz] | difference |")
    print("|---|---|---:|---:|---:|---:|")
    for name, solver, mode, r, c, diff in mode_rows:
        cs = "–" if c is None else f"{c:.6g}"
        ds = "–" if diff is None else f"{100 * diff:+.3f} %"
        print(f"| {name} | {solver} | {mode} | {r:.6g} | {cs} | {ds} |")
    if failures:
        print("\nunexpected: " + "; ".join(failures))
        return 1
    print("\nevery deck gives the outcome the manifest expects")
    return 0


if __name__ == "__main__":
    sys.exit(main())
