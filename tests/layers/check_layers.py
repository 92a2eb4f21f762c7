#!/usr/bin/python3
"""The engine's layers hold: an upward include does not compile.

    check_layers.py COMPILE_COMMANDS ROOT LAYER...   (LAYER: bottom first)

Each probe is compiled (-fsyntax-only) with the flags the build gives a real
source of the layer (from compile_commands.json), so it fails exactly as an
upward include in that layer would:
- every public header of the layer and of the layers below compiles (so a
  failure below is the include's, not a broken probe's);
- every header of a layer above, public (engine/include/LAYER/granular/) or
  private (engine/src/LAYER/*.hpp), is not found;
- from a program's source (app/render), no private header is found.
"""
import glob
import json
import os
import shlex
import subprocess
import sys
import tempfile

commands_path, root, layers = sys.argv[1], os.path.abspath(sys.argv[2]), sys.argv[3:]
commands = json.load(open(commands_path))
failed = 0


def headers(layer):
    """(public, private) include lines of a layer's headers."""
    public = sorted(glob.glob(os.path.join(root, "engine", "include", layer, "granular", "*.hpp")))
    private = sorted(glob.glob(os.path.join(root, "engine", "src", layer, "*.hpp")))
    return (['"granular/%s"' % os.path.basename(h) for h in public],
            ['"%s"' % os.path.basename(h) for h in private])


def flags_of(folder):
    """The argument list the build compiles a source in `folder` with, minus the
    source, the object and the dependency file."""
    for entry in commands:
        if os.path.dirname(entry["file"]) == folder:
            args = shlex.split(entry["command"]) if "command" in entry else list(entry["arguments"])
            out, skip = [], False
            for a in args:
                if skip:
                    skip = False
                elif a in ("-o", "-c", "-MT", "-MF", "-MQ"):
                    skip = True
                elif a not in ("-MD", "-MMD") and a != entry["file"]:
                    out.append(a)
            return out, entry["directory"]
    sys.exit("no source of %s in %s" % (folder, commands_path))


def compiles(flags, directory, includes):
    with tempfile.TemporaryDirectory() as tmp:
        probe = os.path.join(tmp, "probe.cpp")
        with open(probe, "w") as f:
            f.writelines("#include %s\n" % i for i in includes)
        r = subprocess.run(flags + ["-fsyntax-only", probe], cwd=directory, capture_output=True, text=True)
        return r.returncode == 0, r.stderr


def expect_not_found(what, flags, directory, include):
    global failed
    ok, err = compiles(flags, directory, [include])
    name = include.strip('"')
    if ok:
        failed += 1
        print("FAIL: %s can include %s" % (what, include))
    elif name not in err or ("No such file" not in err and "not found" not in err):
        failed += 1
        print("FAIL: %s including %s fails, but not for want of the header:\n%s" % (what, include, err[:2000]))


for i, layer in enumerate(layers):
    flags, directory = flags_of(os.path.join(root, "engine", "src", layer))
    below = [h for lower in layers[: i + 1] for h in headers(lower)[0]]
    ok, err = compiles(flags, directory, below)
    if not ok:
        failed += 1
        print("FAIL: a %s source cannot include the public headers of its layer and those below:\n%s"
              % (layer, err[:2000]))
    above = [h for upper in layers[i + 1:] for part in headers(upper) for h in part]
    for include in above:
        expect_not_found("a %s source" % layer, flags, directory, include)
    print("ok: %s sees %d headers of its layer and below, not the %d above" % (layer, len(below), len(above)))

flags, directory = flags_of(os.path.join(root, "app", "render"))
private = [h for layer in layers for h in headers(layer)[1]]
for include in private:
    expect_not_found("a program's source (app/render)", flags, directory, include)
print("ok: a program's source sees none of the %d private headers" % len(private))
sys.exit(1 if failed else 0)
