#!/usr/bin/env python3
"""Checks lib/'s layering (docs/architecture.md).

    scripts/lib_layers.py [-v] [OBJDIR]

Every #include "stage/file.h" in lib/ goes to the same stage or to an
earlier one in STAGES, and no two files include each other, directly or
through others. With OBJDIR (the build's obj/lib, holding stage/file.o),
the same for calls: from each object's undefined symbols (nm), no file
calls a later stage's, and no files call each other in a circle. Prints
each offence and exits 1; -v prints what each stage uses. Before it looks
at lib/, it checks itself on small graphs with a known answer."""
import os
import re
import subprocess
import sys

# The pipeline's order: a stage may use the stages before it.
STAGES = ["common", "opencl", "transform", "texture", "scene", "merge", "methods", "warp"]


def later(a, b):
    """Whether the unit or file b lies in a later stage than a."""
    sa, sb = a.split("/")[0], b.split("/")[0]
    return sa in STAGES and sb in STAGES and STAGES.index(sb) > STAGES.index(sa)


def cycles(graph, what):
    """One message per circle of `graph` (unit -> units it uses) found by a
    depth-first walk: "<what> cycle: a -> b -> a"."""
    found, state = [], {}

    def visit(u, path):
        state[u] = 1
        for v in sorted(graph.get(u, ())):
            if state.get(v) == 1:
                found.append("%s cycle: %s" % (what, " -> ".join(path[path.index(v):] + [v])))
            elif v not in state:
                visit(v, path + [v])
        state[u] = 2

    for u in sorted(graph):
        if u not in state:
            visit(u, [u])
    return found


def self_test():
    """The two rules on graphs whose offences are known."""
    ok = (cycles({"a/x": {"a/y"}, "a/y": {"a/x"}}, "call") == ["call cycle: a/x -> a/y -> a/x"]
          and cycles({"common/x": {"common/y"}, "common/y": set()}, "call") == []
          and later("common/error", "warp/warp") and not later("warp/warp", "common/error")
          and not later("scene/texel", "scene/scene"))
    if not ok:
        print("lib_layers: the self-test failed: the checks themselves are wrong")
    return ok


def includes(path):
    with open(path, encoding="utf-8") as f:
        return re.findall(r'^\s*#\s*include\s+"([a-z_]+/[a-z_0-9]+\.(?:h|inc))"', f.read(), re.M)


def call_offences(objdir):
    """Call cycles and calls into later stages, from the objects' symbols."""
    defined, undefined = {}, {}
    for stage in sorted(os.listdir(objdir)):
        d = os.path.join(objdir, stage)
        if not os.path.isdir(d):
            continue
        for name in sorted(os.listdir(d)):
            if not name.endswith(".o"):
                continue
            unit = stage + "/" + name[:-2]
            out = subprocess.run(["nm", os.path.join(d, name)], capture_output=True, text=True,
                                 check=True).stdout
            words = [line.split() for line in out.splitlines()]
            defined[unit] = {w[2] for w in words if len(w) == 3 and w[1] in "TDBR"}
            undefined[unit] = {w[1] for w in words if len(w) == 2 and w[0] == "U"}
    owner = {sym: u for u, syms in defined.items() for sym in syms}
    calls = {u: {owner[s] for s in syms if s in owner and owner[s] != u}
             for u, syms in undefined.items()}
    bad = []
    for u, targets in sorted(calls.items()):
        for t in sorted(targets):
            if later(u, t):
                syms = sorted(s for s in undefined[u] if owner.get(s) == t)
                bad.append("%s calls %s of the later stage %s (%s)"
                           % (u, t, t.split("/")[0], ", ".join(syms)))
    return bad + cycles(calls, "call")


def main():
    if not self_test():
        return 1
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib")
    files = {}
    for stage in sorted(os.listdir(root)):
        d = os.path.join(root, stage)
        if not os.path.isdir(d):
            continue
        for name in sorted(os.listdir(d)):
            if name.endswith((".c", ".h", ".inc")):
                files[stage + "/" + name] = includes(os.path.join(d, name))
    bad = []
    uses = {}
    for f, incs in files.items():
        stage = f.split("/")[0]
        if stage not in STAGES:
            bad.append("%s: the folder %s is not a stage of scripts/lib_layers.py" % (f, stage))
            continue
        for inc in incs:
            to = inc.split("/")[0]
            if inc not in files:
                bad.append("%s: includes %s, which is not in lib/" % (f, inc))
            elif to not in STAGES or later(f, inc):
                bad.append("%s: includes %s, of the later stage %s" % (f, inc, to))
            elif to != stage:
                uses.setdefault(stage, set()).add(to)

    # A header is its .c file's interface, so the file graph joins x.h and
    # x.c: a cycle there is two files calling each other.
    def unit(f):
        return f.rsplit(".", 1)[0]

    graph = {}
    for f, incs in files.items():
        for inc in incs:
            if unit(inc) != unit(f):
                graph.setdefault(unit(f), set()).add(unit(inc))
    bad.extend(cycles(graph, "include"))
    objdir = [a for a in sys.argv[1:] if not a.startswith("-")]
    if objdir:
        bad.extend(call_offences(objdir[0]))
    if "-v" in sys.argv:
        for s in STAGES:
            print("%-10s uses %s" % (s, ", ".join(x for x in STAGES if x in uses.get(s, ())) or "-"))
    for b in bad:
        print("lib_layers: " + b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
