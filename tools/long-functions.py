#!/usr/bin/env python3
"""Lists the functions longer than a limit (default 120 lines) in the C++ sources.

    tools/long-functions.py [--limit N] [--all] [PATH ...]     (default PATH: src include python)

A rough scan, no parser: comments, string and character literals are blanked, then braces are
counted. A block is a function when its header (the text since the previous `;`, `{` or `}`)
has a parameter list, is not a class, struct, union, enum, namespace or initialiser (`= {`), and
it opens at namespace or class scope; lambdas and local classes count towards the function they
are in. Length = lines from the header's first line to the closing brace. A function that stays
long on purpose says why in a comment containing "long-function:" right above it; those are
listed separately (with --all) and do not fail the check. Exit 1 when an unargued function is
over the limit.
"""
import argparse
import os
import re
import sys

SOURCE_EXTENSIONS = (".cpp", ".hpp", ".h", ".cc")


def blank_comments_and_literals(text):
    """The text with comments, strings and character literals replaced by spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                j = n if end < 0 else end + len(m.group(1)) + 2
                out.append(re.sub(r"[^\n]", " ", text[i:j]))
                i = j
            else:
                out.append(c)
                i += 1
        elif c in "\"'":
            # A digit separator (1'000'000) is not a character literal.
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def function_name(header):
    """The name before the parameter list of `header` (the last identifier before the first
    top-level parenthesis), with a class qualifier if present."""
    header = re.sub(r"\s+", " ", header).strip()
    header = re.sub(r"^template ?<.*?> ?", "", header)
    m = re.search(r"([~\w:]+(?:operator\s*\S+?)?)\s*\(", header)
    return m.group(1) if m else header[:40]


def is_function_header(header):
    h = re.sub(r"\s+", " ", header).strip()
    if not h or "(" not in h:
        return False
    if re.match(r"^(template ?<.*?> ?)?(class|struct|union|enum|namespace)\b", h):
        return False
    if re.search(r"(^|[^=!<>])=\s*$", h) or h.endswith("= ") or re.search(r"=\s*\w*\s*$", h):
        return False
    if re.match(r"^(if|for|while|switch|catch|do|else|try|return)\b", h):
        return False
    if h.startswith("#"):
        return False
    return True


def scan(path):
    """(name, first line, length, argued) of every function in `path`."""
    with open(path, encoding="utf-8", errors="replace") as f:
        raw = f.read()
    text = blank_comments_and_literals(raw)
    raw_lines = raw.split("\n")
    # Preprocessor lines are not code for the scan.
    text = "\n".join(" " * len(l) if l.lstrip().startswith("#") else l for l in text.split("\n"))
    functions = []
    stack = []  # kinds of the open blocks: "namespace", "class", "function", "other"
    header_start = 0  # index where the current header began
    line_of = [0] * (len(text) + 1)
    line = 1
    for i, c in enumerate(text):
        line_of[i] = line
        if c == "\n":
            line += 1
    line_of[len(text)] = line
    opened = []  # (kind, start line, name)
    for i, c in enumerate(text):
        if c in ";{}":
            if c == "{":
                header = text[header_start:i]
                parent = opened[-1][0] if opened else "namespace"
                h = re.sub(r"\s+", " ", header).strip()
                if re.match(r"^(inline )?namespace\b", h) or re.match(r'^extern "', h) or h == "extern":
                    kind = "namespace"
                elif parent in ("namespace", "class") and re.match(
                        r"^(template ?<.*?> ?)?(class|struct|union)\b", h) and "(" not in h.split(":")[0]:
                    kind = "class"
                elif parent in ("namespace", "class") and is_function_header(header):
                    kind = "function"
                else:
                    kind = "other"
                # The header's first line: the first non-blank character of the header.
                offset = len(header) - len(header.lstrip())
                start_line = line_of[header_start + offset] if header.strip() else line_of[i]
                opened.append((kind, start_line, function_name(header) if kind == "function" else ""))
            elif c == "}":
                if opened:
                    kind, start_line, name = opened.pop()
                    if kind == "function":
                        end_line = line_of[i]
                        above = "\n".join(raw_lines[max(0, start_line - 8):start_line])
                        functions.append((name, start_line, end_line - start_line + 1,
                                          "long-function:" in above))
            header_start = i + 1
        elif c == ":" and opened and opened[-1][0] == "class":
            # "public:" and friends end a header inside a class body.
            if re.search(r"\b(public|private|protected)\s*$", text[header_start:i]):
                header_start = i + 1
    return functions


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("paths", nargs="*", default=None)
    parser.add_argument("--limit", type=int, default=120)
    parser.add_argument("--all", action="store_true", help="also list the argued exceptions")
    args = parser.parse_args()
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    paths = args.paths or [os.path.join(root, d) for d in ("src", "include", "python")]
    files = []
    for p in paths:
        if os.path.isfile(p):
            files.append(p)
        for directory, _, names in os.walk(p):
            files += [os.path.join(directory, n) for n in sorted(names) if n.endswith(SOURCE_EXTENSIONS)]
    long_ones, argued = [], []
    for path in sorted(files):
        for name, start, length, is_argued in scan(path):
            if length > args.limit:
                (argued if is_argued else long_ones).append((length, os.path.relpath(path, root), start, name))
    for length, path, start, name in sorted(long_ones, reverse=True):
        print(f"{length:5d}  {path}:{start}  {name}")
    if args.all:
        for length, path, start, name in sorted(argued, reverse=True):
            print(f"{length:5d}  {path}:{start}  {name}  (argued: long-function comment)")
    return 1 if long_ones else 0


if __name__ == "__main__":
    sys.exit(main())
