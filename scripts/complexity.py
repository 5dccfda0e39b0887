#!/usr/bin/env python3
"""Function length and cyclomatic complexity of the product's code, measured with pmccabe.

pmccabe cannot parse `namespace a::b {` (it prints nothing for such a file), so every file is
measured from a copy with nested namespaces written out (`namespace a { namespace b {`, and the
closing brace doubled). A file that yields no function, or makes pmccabe write to stderr, counts
as a failure: an unmeasured file must not pass.

Budget (issue 11): at most 3 functions of 61-80 lines and none longer; at most 3 with a
cyclomatic complexity (pmccabe's first column) of 16-25 and none higher.

Usage: scripts/complexity.py [--list N] [ROOT]     exit 0 within budget, 1 over it, 2 on error
"""
import os
import re
import subprocess
import sys
import tempfile

FOLDERS = ["core", "gps", "maps", "mapmatch", "fusion", "sim", "jobs", "apps"]
MAX_LONG, LONG_LINES, MAX_LINES = 3, 60, 80
MAX_COMPLEX, COMPLEX_CC, MAX_CC = 3, 15, 25
NESTED = re.compile(r"^(\s*)namespace\s+([A-Za-z_][\w:]*::[\w:]+)\s*\{(.*)$")


def rewrite(text):
    """Nested namespaces written out; returns the text pmccabe can read."""
    out, closers = [], []
    depth_stack = []  # per open brace: number of closing braces it needs
    for line in text.splitlines():
        m = NESTED.match(line)
        if m:
            names = m.group(2).split("::")
            out.append(m.group(1) + " ".join("namespace %s {" % n for n in names) + m.group(3))
            closers.append(len(names))
            continue
        if re.match(r"^\}\s*//\s*namespace\s+[\w:]*::", line) and closers:
            out.append("}" * closers.pop())
            continue
        out.append(line)
    return "\n".join(out) + "\n"


def sources(root):
    for folder in FOLDERS:
        for dirpath, _, files in os.walk(os.path.join(root, folder)):
            for f in sorted(files):
                if f.endswith((".cpp", ".hpp", ".h", ".cc")):
                    yield os.path.join(dirpath, f)


def main(argv):
    list_n = 0
    args = argv[1:]
    if args[:1] == ["--list"]:
        list_n = int(args[1])
        args = args[2:]
    root = args[0] if args else os.path.join(os.path.dirname(__file__), "..")
    rows, failures = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for path in sources(root):
            rel = os.path.relpath(path, root)
            with open(path, encoding="utf-8") as fh:
                text = fh.read()
            copy = os.path.join(tmp, rel.replace(os.sep, "__"))
            with open(copy, "w", encoding="utf-8") as fh:
                fh.write(rewrite(text))
            r = subprocess.run(["pmccabe", copy], capture_output=True, text=True)
            if r.returncode != 0 or r.stderr.strip():
                failures.append("%s: pmccabe: %s" % (rel, r.stderr.strip() or r.returncode))
                continue
            got = 0
            for line in r.stdout.splitlines():
                parts = line.split("\t")
                if len(parts) < 6:
                    continue
                cc, _, _, first, nlines = (int(p) for p in parts[:5])
                name = parts[5].split(": ", 1)[-1]
                rows.append((cc, nlines, "%s:%d" % (rel, first), name))
                got += 1
            has_body = re.search(r"\)\s*(const\s*)?(noexcept\s*)?(override\s*)?\{", text)
            if got == 0 and path.endswith((".cpp", ".cc")) and has_body:
                failures.append("%s: pmccabe found no function" % rel)
    longest = sorted(rows, key=lambda r: -r[1])
    hardest = sorted(rows, key=lambda r: -r[0])
    n_long = sum(1 for r in rows if LONG_LINES < r[1] <= MAX_LINES)
    n_too_long = sum(1 for r in rows if r[1] > MAX_LINES)
    n_complex = sum(1 for r in rows if COMPLEX_CC < r[0] <= MAX_CC)
    n_too_complex = sum(1 for r in rows if r[0] > MAX_CC)
    print("functions measured: %d in %d files" % (len(rows), len({r[2].split(':')[0] for r in rows})))
    print("lines 61-80: %d (at most %d), over 80: %d (none)" % (n_long, MAX_LONG, n_too_long))
    print("complexity 16-25: %d (at most %d), over 25: %d (none)" % (n_complex, MAX_COMPLEX, n_too_complex))
    for r in longest:
        if r[1] > LONG_LINES or (list_n and longest.index(r) < list_n):
            print("  long   %4d lines  cc %3d  %s  %s" % (r[1], r[0], r[2], r[3]))
    for r in hardest:
        if r[0] > COMPLEX_CC or (list_n and hardest.index(r) < list_n):
            print("  complex cc %3d  %4d lines  %s  %s" % (r[0], r[1], r[2], r[3]))
    for f in failures:
        print("  FAILED " + f)
    ok = (n_long <= MAX_LONG and n_too_long == 0 and n_complex <= MAX_COMPLEX
          and n_too_complex == 0 and not failures)
    print("within budget" if ok else "OVER BUDGET")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
