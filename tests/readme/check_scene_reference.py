#!/usr/bin/python3
"""The docs say what the program reads.

    check_scene_reference.py GENERATOR ROOT

- docs/scene_reference.md's block scene_reference is what GENERATOR (the
  granular_scene_reference tool) prints from the settings' specs now
  (regenerate: tests/readme/update_readme.py --only scene_reference);
- every code block of docs/contributing.md marked <!-- quoted from PATH --> is
  still, line for line, in that source file.
"""
import difflib
import os
import re
import subprocess
import sys

generator, root = sys.argv[1], sys.argv[2]
failed = 0

doc = open(os.path.join(root, "docs", "scene_reference.md")).read()
m = re.search(r"<!-- begin:scene_reference -->\n(.*?)<!-- end:scene_reference -->", doc, re.S)
want = subprocess.run([generator], capture_output=True, text=True, check=True).stdout
if not m:
    failed += 1
    print("FAIL: docs/scene_reference.md has no block scene_reference")
elif m.group(1) != want:
    failed += 1
    print("FAIL: docs/scene_reference.md is not what the specs give; run "
          "tests/readme/update_readme.py --only scene_reference:")
    sys.stdout.writelines(difflib.unified_diff(m.group(1).splitlines(True), want.splitlines(True),
                                               "docs/scene_reference.md", "the specs"))
else:
    print("ok: docs/scene_reference.md, %d keys" % (want.count("\n") - 2))

contributing = open(os.path.join(root, "docs", "contributing.md")).read()
quotes = re.findall(r"<!-- quoted from (\S+) -->\n```\w*\n(.*?)```", contributing, re.S)
for path, block in quotes:
    source = open(os.path.join(root, path)).read()
    if block not in source:
        failed += 1
        print("FAIL: docs/contributing.md quotes %s, which no longer holds:\n%s" % (path, block))
    else:
        print("ok: docs/contributing.md quotes %s (%d lines)" % (path, block.count("\n")))
if not quotes:
    failed += 1
    print("FAIL: docs/contributing.md quotes no source")
sys.exit(1 if failed else 0)
