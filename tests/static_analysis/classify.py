#!/usr/bin/env python3
"""classify.py TOOL FINDINGS ROOT KNOWN: tests/static_analysis.sh's verdict on one tool's findings.

FINDINGS: one finding a line, `file:line:col: ... [check]` (clang-tidy) or `... [id]` (cppcheck).
KNOWN (TEMPORARY, tests/static_analysis/known-findings.txt): `TOOL FILE CHECK  # fix` lines, each
allowing one finding of CHECK in FILE at any line. Prints every finding marked known or NEW, every
known line left unmatched as STALE, then `RESULT new known stale`.
"""
import collections
import os
import re
import sys


def main():
    tool, path, root, known_path = sys.argv[1:5]
    known = collections.Counter()
    if os.path.exists(known_path):
        for line in open(known_path, encoding="utf-8"):
            fields = line.split("#", 1)[0].split()
            if len(fields) == 3 and fields[0] == tool:
                known[(fields[1], fields[2])] += 1
    new = matched = 0
    for line in open(path, encoding="utf-8"):
        line = line.rstrip("\n")
        m = re.match(r"(.+?):\d+:\d+: .*\[([^\]]+)\]$", line)
        key = ("", "")
        if m:
            f = m.group(1)
            key = (os.path.relpath(f, root) if os.path.isabs(f) else f, m.group(2).split(",")[0])
        if known[key] > 0:
            known[key] -= 1
            matched += 1
            print("  known (owner to fix): " + line)
        else:
            new += 1
            print("  NEW: " + line)
    stale = 0
    for (f, check), n in sorted(known.items()):
        for _ in range(n):
            stale += 1
            print("  STALE known finding, no longer reported (delete its line): %s %s %s" % (tool, f, check))
    print("RESULT %d %d %d" % (new, matched, stale))


if __name__ == "__main__":
    main()
