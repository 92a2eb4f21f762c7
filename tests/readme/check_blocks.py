#!/usr/bin/python3
"""Every generated block of the README and docs/*.md holds numbers, not nothing.

    check_blocks.py ROOT

A block (<!-- begin:NAME --> ... <!-- end:NAME -->, written by update_readme.py)
fails when it is empty, when a Markdown table in it has a header and no rows, or
when it prints nan where a number is promised. A block known to be stale names
its issue below and is reported, not failed, until that issue regenerates it.
"""
import os
import re
import sys

KNOWN_STALE = {}

root = sys.argv[1]
files = [os.path.join(root, "README.md")]
docs = os.path.join(root, "docs")
if os.path.isdir(docs):
    files += sorted(os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md"))
failed = checked = 0
for path in files:
    text = open(path).read()
    for m in re.finditer(r"<!-- begin:(\w+) -->\n(.*?)<!-- end:\1 -->", text, re.S):
        name, body = m.group(1), m.group(2)
        problems = []
        if not body.strip():
            problems.append("empty")
        if re.search(r"\bnan\b", body, re.I):
            problems.append("nan where a number is promised")
        lines = body.splitlines()
        for i, line in enumerate(lines):
            if re.match(r"^\|[-| ]+\|$", line.strip()) and i > 0 and lines[i - 1].strip().startswith("|"):
                if i + 1 >= len(lines) or not lines[i + 1].strip().startswith("|"):
                    problems.append("a table with a header and no rows")
        checked += 1
        rel = os.path.relpath(path, root)
        if problems and name in KNOWN_STALE:
            print("stale (known): %s block %s: %s (%s)" % (rel, name, ", ".join(problems), KNOWN_STALE[name]))
        elif problems:
            failed += 1
            print("FAIL: %s block %s: %s" % (rel, name, ", ".join(problems)))
        else:
            print("ok: %s block %s" % (rel, name))
if checked == 0:
    print("no generated blocks found")
    sys.exit(1)
sys.exit(1 if failed else 0)
