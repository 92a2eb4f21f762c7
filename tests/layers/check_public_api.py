#!/usr/bin/python3
"""The engine's public API is narrow: engine/include holds only what the programs
and the Python module need (docs/architecture.md, "The public API").

    check_public_api.py ROOT

Fails when
- a header under engine/include/ is included neither by app/ nor python/ nor
  another public header that they reach (it belongs beside its sources,
  engine/src/LAYER/);
- a public header includes a private one (engine/src/LAYER/*.hpp), which a
  program could then not compile, or which would make the private one public
  in all but name;
- docs/architecture.md's table of public headers, or its count, is not the
  headers under engine/include/.
Includes are read from the text: `#include "granular/NAME.hpp"` names a public
header, a bare `#include "NAME.hpp"` a private one. engine.layers checks the
same boundary with the compiler from the other side (a program finds no private
header).
"""
import glob
import os
import re
import signal
import sys

signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # piped into head: stop quietly

root = os.path.abspath(sys.argv[1])
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def includes(path):
    with open(path, encoding="utf-8") as f:
        return INCLUDE.findall(f.read())


public = {os.path.basename(p): p for p in glob.glob(os.path.join(root, "engine", "include", "*", "granular", "*.hpp"))}
private = {os.path.basename(p) for p in glob.glob(os.path.join(root, "engine", "src", "*", "*.hpp"))}
failed = 0

# Who names each public header: the programs, the module, and the public headers.
users = {name: set() for name in public}
for folder in ("app", "python"):
    for path in glob.glob(os.path.join(root, folder, "**", "*.[ch]pp"), recursive=True):
        for inc in includes(path):
            name = inc[len("granular/"):] if inc.startswith("granular/") else None
            if name in users:
                users[name].add(os.path.relpath(path, root).split(os.sep)[0])
for name, path in sorted(public.items()):
    for inc in includes(path):
        if inc.startswith("granular/"):
            if inc[len("granular/"):] in users:
                users[inc[len("granular/"):]].add("granular/" + name)
            else:
                failed += 1
                print("FAIL: public %s includes %s, which is not a public header" % (name, inc))
        elif inc in private:
            failed += 1
            print("FAIL: public %s includes the private %s (forward-declare what it needs, or move it)" % (name, inc))

# What a program can reach: the headers app/ and python/ name, and what those
# include in turn (a header only an unused public header includes is unused too).
reached = {n for n in public if users[n] & {"app", "python"}}
todo = list(reached)
while todo:
    for inc in includes(public[todo.pop()]):
        name = inc[len("granular/"):] if inc.startswith("granular/") else None
        if name in public and name not in reached:
            reached.add(name)
            todo.append(name)
for name in sorted(public):
    if name not in reached:
        failed += 1
        print("FAIL: %s is public but neither app/, python/ nor a public header they reach includes it: move it "
              "to engine/src/LAYER/ beside its sources" % os.path.relpath(public[name], root))

# docs/architecture.md lists the public headers, one row each, and says how many:
# a header added or made private is a row and the count changed there too.
with open(os.path.join(root, "docs", "architecture.md"), encoding="utf-8") as f:
    doc = f.read()
rows = set(re.findall(r"^\| \w+ \| `(\w+)` \|", doc, re.M))
names = {n[:-len(".hpp")] for n in public}
for n in sorted(names - rows):
    failed += 1
    print("FAIL: docs/architecture.md's table of public headers has no row for %s" % n)
for n in sorted(rows - names):
    failed += 1
    print("FAIL: docs/architecture.md lists %s, which is not a public header" % n)
said = re.search(r"include in turn: (\d+) headers", doc)
if not said or int(said.group(1)) != len(public):
    failed += 1
    print("FAIL: docs/architecture.md says %s public headers, there are %d" % (said.group(1) if said else "no count of",
                                                                               len(public)))

named = sorted(n for n in public if users[n] & {"app", "python"})
print("ok: %d public headers, %d of them named by app/ or python/; %d private" % (len(public), len(named), len(private)))
for name in sorted(public):
    print("  %-24s %s" % (name, ", ".join(sorted(users[name]))))
sys.exit(1 if failed else 0)
