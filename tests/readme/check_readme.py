#!/usr/bin/python3
"""What the README quotes from a command is what the binary prints now.

    check_readme.py GRANULAR_BINARY README.md

Every indented "$ granular run|jam ... --quiet" line in the README is run (in a
scratch folder) and its output compared with the line quoted under it; an
indented "$ granular ensemble ... --quiet" line with the lines quoted under it,
up to the next "$" line or the end of the indented block.
"""
import os
import re
import subprocess
import sys
import tempfile

binary, readme = sys.argv[1], sys.argv[2]
lines = open(readme).read().splitlines()
failed = checked = 0
for i, line in enumerate(lines):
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
        print("README line %d: granular %s\n  quoted: %s\n  prints: %s (exit %d)\n%s" %
              (i + 1, m.group(1), quoted, got, out.returncode, out.stderr[-500:]))
    else:
        print("ok: granular %s" % m.group(1))
if checked < 2:
    print("no quoted run lines found in %s" % readme)
    sys.exit(1)
sys.exit(1 if failed else 0)
