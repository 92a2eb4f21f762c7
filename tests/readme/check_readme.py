#!/usr/bin/python3
"""What the README and docs/ quote from a command is what the binary prints now.

    check_readme.py GRANULAR_BINARY ROOT

Every indented "$ granular run|jam ... --quiet" line in README.md or docs/*.md is run (in a
scratch folder) and its output compared with the line quoted under it; an
indented "$ granular ensemble ... --quiet" line with the lines quoted under it,
up to the next "$" line or the end of the indented block.
"""
import os
import re
import subprocess
import sys
import tempfile

binary, root = sys.argv[1], sys.argv[2]
docs = os.path.join(root, "docs")
files = [os.path.join(root, "README.md")] + sorted(
    os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md"))
quotes = []  # (file, line index, lines)
for path in files:
    lines = open(path).read().splitlines()
    quotes += [(os.path.relpath(path, root), i, lines) for i in range(len(lines))]
failed = checked = 0
for readme, i, lines in quotes:
    line = lines[i]
    m = re.match(r"^    \$ granular ((run|jam) \S+ --quiet|ensemble \S+ --seeds \S+ --out \S+ --quiet)$", line)
    if not m or i + 1 >= len(lines):
        continue
    quoted = lines[i + 1].strip()
    if m.group(1).startswith("ensemble"):
        block = []
        for follow in lines[i + 1:]:
            if not follow.startswith("    ") or follow.startswith("    $"):
                break
            block.append(follow.strip())
        quoted = "\n".join(block)
    work = tempfile.mkdtemp()
    args = m.group(1).split()
    out = subprocess.run([binary, *args], cwd=work, capture_output=True, text=True)
    got = out.stdout.strip()
    checked += 1
    if out.returncode != 0 or got != quoted:
        failed += 1
        print("%s line %d: granular %s\n  quoted: %s\n  prints: %s (exit %d)\n%s" %
              (readme, i + 1, m.group(1), quoted, got, out.returncode, out.stderr[-500:]))
    else:
        print("ok: granular %s" % m.group(1))
if checked < 2:
    print("no quoted run lines found in README.md and docs/")
    sys.exit(1)
sys.exit(1 if failed else 0)
