#!/usr/bin/env python3
"""Checks lib/'s layering (docs/architecture.md).

    scripts/lib_layers.py [-v] [OBJDIR]

Every #include "stage/file.h" in lib/ goes to the same stage or to an
earlier one in STAGES, and no two files include each other, directly or
through others. With OBJDIR (the build's obj/lib, holding stage/file.o),
the same for calls: from each object's undefined symbols (nm), no file
calls a later stage's, and no files call each other in a circle. Prints
each offence and exits 1; -v prints what each stage uses."""
import os
import re
import subprocess
import sys

# The pipeline's order: a stage may use the stages before it.
STAGES = ["common", "opencl", "transform", "texture", "scene", "merge", "methods", "warp"]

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
            defined[unit] = {l.split()[2] for l in out.splitlines()
                             if len(l.split()) == 3 and l.split()[1] in "TDBR"}
            undefined[unit] = {l.split()[1] for l in out.splitlines()
                               if len(l.split()) == 2 and l.split()[0] == "U"}
    owner = {sym: u for u, syms in defined.items() for sym in syms}
    calls = {u: sorted({owner[s] for s in syms if s in owner and owner[s] != u})
             for u, syms in undefined.items()}
    bad = []
    for u, targets in sorted(calls.items()):
        for t in targets:
            a, b = u.split("/")[0], t.split("/")[0]
            if a in STAGES and b in STAGES and STAGES.index(b) > STAGES.index(a):
                syms = sorted(s for s in undefined[u] if owner.get(s) == t)
                bad.append("%s calls %s of the later stage %s (%s)" % (u, t, b, ", ".join(syms)))
    state = {}
    def visit(u, path):
        state[u] = 1
        for v in calls.get(u, ()):
            if state.get(v) == 1:
                bad.append("call cycle: " + " -> ".join(path[path.index(v):] + [v]))
            elif v not in state:
                visit(v, path + [v])
        state[u] = 2
    for u in sorted(calls):
        if u not in state:
            visit(u, [u])
    return bad

def main():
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
            elif to not in STAGES or STAGES.index(to) > STAGES.index(stage):
                bad.append("%s: includes %s, of the later stage %s" % (f, inc, to))
            elif to != stage:
                uses.setdefault(stage, set()).add(to)
    # A .c file "uses" a header; a header is its .c file's interface, so the
    # file graph joins x.h and x.c: a cycle there is two files calling each other.
    def unit(f):
        return f.rsplit(".", 1)[0]
    graph = {}
    for f, incs in files.items():
        for inc in incs:
            if unit(inc) != unit(f):
                graph.setdefault(unit(f), set()).add(unit(inc))
    state = {}
    def visit(u, path):
        state[u] = 1
        for v in sorted(graph.get(u, ())):
            if state.get(v) == 1:
                bad.append("include cycle: " + " -> ".join(path[path.index(v):] + [v]))
            elif v not in state:
                visit(v, path + [v])
        state[u] = 2
    for u in sorted(graph):
        if u not in state:
            visit(u, [u])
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
