#!/usr/bin/python3
"""The documentation stands on its own: every link and picture in README.md and
docs/*.md names a file in the repository, and none cites a path outside it.

    check_links.py ROOT
"""
import os
import re
import sys

root = os.path.realpath(sys.argv[1])
docs = os.path.join(root, "docs")
files = [os.path.join(root, "README.md")] + sorted(
    os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md"))
# A path that leaves the repository: ../shared and its like, or a machine's own folders.
outside = re.compile(r"\.\./shared|/work/|/tmp/|/home/|/root/")
link = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
problems = []
for path in files:
    name = os.path.relpath(path, root)
    for number, line in enumerate(open(path, encoding="utf-8").read().splitlines(), 1):
        if outside.search(line):
            problems.append("%s:%d cites a path outside the repository: %s" % (name, number, line.strip()))
        for target in link.findall(line):
            if re.match(r"[a-z]+://|mailto:|#", target):
                continue
            file = os.path.realpath(os.path.join(os.path.dirname(path), target.split("#")[0]))
            if not file.startswith(root + os.sep):
                problems.append("%s:%d links outside the repository: %s" % (name, number, target))
            elif not os.path.exists(file):
                problems.append("%s:%d links to a missing file: %s" % (name, number, target))
print("\n".join(problems) or "%d files, every link inside the repository and present" % len(files))
sys.exit(1 if problems or len(files) < 2 else 0)
