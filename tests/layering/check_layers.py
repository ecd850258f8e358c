#!/usr/bin/env python3
"""The library's layering, checked from its #include lines.

plumb is four libraries, each a CMake target: core <- io <- sim <- report
(docs/architecture.md). A file of a library may include its own library's
headers and those of the libraries below it, never one above. A library's
public headers are include/plumb/<lib>/x.hpp, included as <plumb/<lib>/x.hpp>;
its private ones are src/<lib>/x.hpp, included as "<lib>/x.hpp"; no public
header includes a private one (the installed headers must compile alone).

A concept is a header and the source of the same name in one library, with
its private part, src/<lib>/<name>_detail.hpp, when it has one; no two
concepts may include each other, directly or through others (no include
cycle between concepts).

Usage: check_layers.py ROOT     exit 0 when ROOT's src/ and include/ follow
                                these rules, else 1 with one line per fault.
"""
import os
import re
import sys

LIBS = ["core", "io", "sim", "report"]
RANK = {lib: k for k, lib in enumerate(LIBS)}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)


def files_of(root):
    """(path relative to root, library, public?) of every header and source."""
    out = []
    for lib in LIBS:
        for base, public in ((os.path.join("include", "plumb", lib), True), (os.path.join("src", lib), False)):
            d = os.path.join(root, base)
            if not os.path.isdir(d):
                continue
            for dirpath, dirnames, filenames in os.walk(d):
                if dirpath != d:
                    out.append((os.path.relpath(dirpath, root), lib, None))  # a subfolder: refused
                    continue
                for f in sorted(filenames):
                    if f.endswith((".hpp", ".cpp", ".h", ".c")):
                        out.append((os.path.join(base, f), lib, public))
    return out


def target_of(spec, quote, own_lib):
    """(library, concept, public?) an include names, or None when it is not plumb's."""
    parts = spec.split("/")
    if len(parts) == 3 and parts[0] == "plumb" and parts[1] in LIBS:
        return parts[1], os.path.splitext(parts[2])[0], True
    if quote == '"' and len(parts) == 2 and parts[0] in LIBS:
        return parts[0], os.path.splitext(parts[1])[0], False
    if quote == '"' and len(parts) == 1:
        return own_lib, os.path.splitext(parts[0])[0], False
    if parts[0] == "plumb":
        return "?", spec, True
    return None


def concept_name(stem):
    """The concept a file belongs to: x_detail.hpp is the private part of x."""
    return stem[: -len("_detail")] if stem.endswith("_detail") else stem


def check(root):
    faults = []
    edges = {}
    for rel, lib, public in files_of(root):
        if public is None:
            faults.append(f"{rel}: a subfolder of a library (headers and sources stand directly in its folder)")
            continue
        concept = (lib, concept_name(os.path.splitext(os.path.basename(rel))[0]))
        edges.setdefault(concept, set())
        with open(os.path.join(root, rel), encoding="utf-8") as fh:
            text = fh.read()
        for m in INCLUDE.finditer(text):
            quote, spec = m.group(1), m.group(2)
            line = text.count("\n", 0, m.start()) + 1
            t = target_of(spec, quote, lib)
            if t is None:
                continue
            tlib, tname, tpublic = t
            tname = concept_name(tname)
            where = f"{rel}:{line}"
            if tlib == "?":
                faults.append(f"{where}: includes <{spec}>, which is in no library (plumb/<lib>/x.hpp)")
                continue
            if RANK[tlib] > RANK[lib]:
                faults.append(f"{where}: {lib} includes {spec}, of {tlib}, a library above it "
                              f"({' <- '.join(LIBS)})")
            if public and not tpublic:
                faults.append(f"{where}: the public header includes the private header \"{spec}\"")
            if (tlib, tname) != concept:
                edges[concept].add((tlib, tname))
    faults += [f"include cycle between concepts: {c}" for c in cycles(edges)]
    return faults


def cycles(edges):
    """Each strongly connected set of two or more concepts, as 'a -> b -> a'."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            scc = []
            while True:
                w = stack.pop()
                on.discard(w)
                scc.append(w)
                if w == v:
                    break
            if len(scc) > 1:
                out.append(" -> ".join(f"{a}/{b}" for a, b in sorted(scc)))

    sys.setrecursionlimit(10000)
    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[-2].strip(), file=sys.stderr)
        return 2
    faults = check(argv[1])
    for f in faults:
        print(f)
    if not faults:
        print(f"layering: {len(files_of(argv[1]))} files follow {' <- '.join(LIBS)}, no include cycle")
    return 1 if faults else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
