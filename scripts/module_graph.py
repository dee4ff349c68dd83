#!/usr/bin/env python3
"""The dependency graph of pfem's top-level modules, read from the `crate::`
paths in src/ (comments and test modules left out), and its cycles.

    scripts/module_graph.py          # one line per module: its dependencies
    scripts/module_graph.py --dot    # the graph in Graphviz DOT

Exits 1 when two modules depend on each other through any chain.
"""
import collections
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src")


def modules():
    mods = set()
    for f in os.listdir(ROOT):
        if f.endswith(".rs") and f not in ("lib.rs", "main.rs"):
            mods.add(f[:-3])
        elif os.path.isdir(os.path.join(ROOT, f)):
            mods.add(f)
    return mods


def sources(m):
    if os.path.exists(os.path.join(ROOT, m + ".rs")):
        yield os.path.join(ROOT, m + ".rs")
    for d, _, files in os.walk(os.path.join(ROOT, m)):
        for f in files:
            if f.endswith(".rs") and f != "tests.rs":
                yield os.path.join(d, f)


def code(path):
    text = open(path, encoding="utf-8").read()
    text = re.sub(r"#\[cfg\(test\)\]\s*mod [a-z_]*tests\s*\{.*", "", text, flags=re.S)
    return "\n".join(l for l in text.split("\n") if not l.strip().startswith("//"))


def graph():
    mods = modules()
    dep = collections.defaultdict(set)
    for m in mods:
        for p in sources(m):
            t = code(p)
            names = re.findall(r"crate::([a-z_]+)", t)
            for group in re.findall(r"use crate::\{([^}]*)\}", t):
                names += re.findall(r"\b([a-z_]+)\b", group)
            dep[m] |= {n for n in names if n in mods and n != m}
    return mods, dep


def cycles(mods, dep):
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(dep[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for m in sorted(mods):
        if m not in index:
            visit(m)
    return found


def main():
    mods, dep = graph()
    if "--dot" in sys.argv:
        print("digraph pfem {")
        for m in sorted(mods):
            for d in sorted(dep[m]):
                print(f'  "{m}" -> "{d}";')
        print("}")
    else:
        for m in sorted(mods):
            print(f"{m:10} -> {' '.join(sorted(dep[m]))}")
    found = cycles(mods, dep)
    for c in found:
        print("import cycle: " + " <-> ".join(c), file=sys.stderr)
    sys.exit(1 if found else 0)


if __name__ == "__main__":
    main()
