#!/usr/bin/env python3
"""Fails (exit 1) when the modules of a crate import each other in a cycle.

    scripts/check_cycles.py crates/rotordyn-cli/src [crates/rotordyn/src ...]

One node per source file (`a/b.rs` and `a/b/mod.rs` are module `a::b`). An edge A -> B for every
path in A that names B: `crate::…` and `super::…` paths (also inside `use` groups), and in a
`mod.rs`/`lib.rs` a bare `child::…` path outside `mod` declarations and `pub use` re-exports (a
module that re-exports its children is a facade, not a dependency). Comments, string literals
and `#[cfg(test)]` code are skipped. Every strongly connected component of more than one file
is printed with its edges.
"""
import os
import re
import sys


def modules(root):
    """Module path (tuple) -> file, for every .rs file under `root`."""
    files = {}
    for dp, _, fn in os.walk(root):
        for f in fn:
            if f.endswith(".rs"):
                p = os.path.join(dp, f)
                rel = os.path.relpath(p, root)[:-3].split(os.sep)
                if rel[-1] in ("mod", "lib", "main"):
                    rel = rel[:-1]
                files[tuple(rel)] = p
    return files


def resolve(files, path):
    """The longest prefix of `path` that is a file's module ('' when none)."""
    for n in range(len(path), -1, -1):
        if tuple(path[:n]) in files:
            return tuple(path[:n])
    return ()


PATH = re.compile(
    r"(?<![\w(])(crate|super)((?:::\w+)*)(?:::\{([^{}]*(?:\{[^{}]*\}[^{}]*)*)\})?(?=::|\W)"
)
REEXPORT_OR_DECL = re.compile(r"\s*(pub(\([^)]*\))?\s+use|(pub(\([^)]*\))?\s+)?mod)\s")


def source(p):
    src = open(p, encoding="utf-8").read()
    src = re.sub(r"//[^\n]*", "", src)
    src = src.replace("'\"'", "")
    src = re.sub(r'"(\\.|[^"\\])*"', '""', src, flags=re.S)
    return re.split(r"#\[cfg\(test\)\]", src)[0]


def edges_of(files):
    edges = {m: set() for m in files}
    for m, p in files.items():
        src = source(p)
        is_mod = os.path.basename(p) in ("mod.rs", "lib.rs", "main.rs")
        for mm in PATH.finditer(src):
            base = mm.group(1)
            segs = [s for s in mm.group(2).split("::") if s]
            lists = [segs]
            if mm.group(3) is not None:
                lists = []
                for g in re.split(r",(?![^{]*\})", mm.group(3)):
                    g = re.sub(r"\{.*", "", g.strip()).strip(":").strip()
                    if g:
                        lists.append(segs + [s for s in g.split("::") if s and s != "self"])
            for s in lists:
                full = s if base == "crate" else list(m)[:-1] + s
                t = resolve(files, full)
                if t not in (m, ()):
                    edges[m].add(t)
        if is_mod:
            body = "\n".join(l for l in src.split("\n") if not REEXPORT_OR_DECL.match(l))
            for k in files:
                if len(k) == len(m) + 1 and k[: len(m)] == m:
                    if re.search(r"(?<![:\w])" + k[-1] + r"::", body):
                        edges[m].add(k)
    return edges


def cycles(edges):
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]
    sys.setrecursionlimit(10000)

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges[v]:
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
                out.append(comp)

    for v in edges:
        if v not in index:
            visit(v)
    return out


def main(roots):
    bad = 0
    for root in roots:
        edges = edges_of(modules(root))
        for comp in cycles(edges):
            bad += 1
            name = lambda m: "::".join(m) or "crate"
            print(f"{root}: import cycle of {len(comp)} files: {sorted(map(name, comp))}")
            for m in comp:
                print(f"    {name(m)} -> {sorted(name(t) for t in edges[m] if t in comp)}")
    if bad == 0:
        print(f"no import cycle in {', '.join(roots)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
