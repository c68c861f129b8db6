#!/usr/bin/env python3
"""Checks every `#include <carbody/MODULE/...>` in include/ and src/ against the layering table of
docs/ARCHITECTURE.md.

The table (section "Layering") lists each module and the modules it builds on; a module may include
itself, the modules it builds on and, transitively, everything those build on. The table of
exceptions lists single files allowed one arrow against the layering, each with its reason.
Exit 0 when every include follows the table; exit 1 listing each offending file, line and arrow.

Usage: check_layering.py SOURCE_DIR [--self-test]
--self-test adds an arrow against the table (solver -> io) to a copy of the tree's includes and
checks that it is reported: the check itself can fail.
"""
import re
import sys
from pathlib import Path

INCLUDE = re.compile(r'^\s*#\s*include\s*<carbody/(\w+)/([\w./]+)>')


def read_tables(doc: Path):
    """Returns ({module: set(direct bases)}, {(file, target_module)}) from docs/ARCHITECTURE.md."""
    text = doc.read_text(encoding='utf-8')
    layering = text.split('## Layering', 1)[1].split('\n## ', 1)[0]
    builds_on, exceptions = {}, set()
    section = None
    for line in layering.splitlines():
        if line.startswith('### Exceptions'):
            section = 'exceptions'
            continue
        cells = [c.strip().strip('`') for c in line.strip().strip('|').split('|')]
        if not line.startswith('|') or len(cells) < 2 or set(cells[0]) <= set('-: '):
            continue
        if cells[0] in ('module', 'file'):
            continue
        if section == 'exceptions':
            exceptions.add((cells[0], cells[1]))
        else:
            bases = {b.strip().strip('`') for b in cells[1].split(',')} - {'', '—', '-'}
            builds_on[cells[0]] = bases
    return builds_on, exceptions


def closure(builds_on):
    allowed = {}

    def visit(module, stack=()):
        if module in allowed:
            return allowed[module]
        if module in stack:
            raise SystemExit(f'layering table: cycle through {module}')
        if module not in builds_on:
            raise SystemExit(f'layering table: module {module} is used but has no row')
        result = {module}
        for base in builds_on[module]:
            result |= visit(base, stack + (module,))
        allowed[module] = result
        return result

    for module in builds_on:
        visit(module)
    return allowed


def module_of(path: Path, root: Path):
    parts = path.relative_to(root).parts
    if parts[0] == 'include':
        return parts[2]  # include/carbody/<module>/...
    return parts[1]  # src/<module>/...


def includes(root: Path):
    for top in ('include', 'src'):
        for path in sorted((root / top).rglob('*')):
            if path.suffix not in ('.hpp', '.cpp', '.h'):
                continue
            for number, line in enumerate(path.read_text(encoding='utf-8').splitlines(), 1):
                match = INCLUDE.match(line)
                if match:
                    yield path, number, match.group(1)


def violations(root: Path, extra=()):
    builds_on, exceptions = read_tables(root / 'docs' / 'ARCHITECTURE.md')
    allowed = closure(builds_on)
    found = []
    for path, number, target in list(includes(root)) + list(extra):
        module = module_of(path, root)
        if module not in allowed:
            found.append(f'{path.relative_to(root)}: module "{module}" has no row in the table')
            continue
        if target in allowed[module]:
            continue
        if (str(path.relative_to(root)), target) in exceptions:
            continue
        found.append(f'{path.relative_to(root)}:{number}: {module} -> {target} is against the layering')
    return found


def main():
    root = Path(sys.argv[1]).resolve()
    if '--self-test' in sys.argv:
        planted = (root / 'src' / 'solver' / 'modal_solver.cpp', 1, 'io')
        found = violations(root, extra=[planted])
        if not any('solver -> io' in f for f in found):
            print('self-test: a planted solver -> io include was NOT reported')
            return 1
        print('self-test: the planted solver -> io include is reported')
        return 0
    found = violations(root)
    for line in found:
        print(line)
    if found:
        print(f'{len(found)} include(s) against docs/ARCHITECTURE.md "Layering": change the include, '
              'or, if the arrow is right, change the table (with the reason) in the same commit')
        return 1
    print('layering: every #include <carbody/...> follows docs/ARCHITECTURE.md')
    return 0


if __name__ == '__main__':
    sys.exit(main())
