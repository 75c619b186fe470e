#!/usr/bin/env python3
"""The module imports of a Rust crate, per file, and the circles among them.

    python3 scripts/module-graph.py crates/model/src [--list]

Reads every `.rs` file under the crate's `src/` folder and resolves each path it names through
`crate::`, `super::` or `self::` (in `use` statements and in code; comments are skipped) to the
file of the module that holds it. Two graphs are checked:

- files: file A -> file B when A names something in B. A module naming its own descendants in a
  `pub use` re-export is not counted (that is its table of contents, not a use); every other
  reference is.
- rooms: the first component of a module path (`hgnn`, `engine`, `spec`, ...). Room A -> room B
  when a file of A names something in B. The crate root (`lib.rs`, `main.rs`) is left out.

It prints each circle it finds (a strongly connected set of more than one node) and exits 1 when
there is one, 0 otherwise. `--list` prints every file's imports first. docs/architecture.md says
which room stands on which; this script is how that is checked.
"""
import re
import sys
from pathlib import Path

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"


def module_of(src: Path, path: Path):
    rel = path.relative_to(src).with_suffix("")
    parts = list(rel.parts)
    if parts in (["lib"], ["main"]):
        return ()
    if parts[-1] == "mod":
        parts = parts[:-1]
    return tuple(parts)


def strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    out = []
    for line in text.splitlines():
        # String literals rarely hold `//` in this code base; a cut inside one only loses a path.
        cut = line.find("//")
        out.append(line if cut < 0 else line[:cut])
    return "\n".join(out)


def expand_use(tree: str):
    """`a::{b, c::{d, e}}` -> ['a::b', 'a::c::d', 'a::c::e']."""
    tree = tree.strip()
    depth = 0
    for i, ch in enumerate(tree):
        if ch == "{":
            if depth == 0:
                prefix = tree[:i]
                inner = tree[i + 1 : tree.rindex("}")]
                items, level, start = [], 0, 0
                for j, c in enumerate(inner):
                    if c == "{":
                        level += 1
                    elif c == "}":
                        level -= 1
                    elif c == "," and level == 0:
                        items.append(inner[start:j])
                        start = j + 1
                items.append(inner[start:])
                result = []
                for item in items:
                    if item.strip():
                        for sub in expand_use(item):
                            result.append(prefix + sub)
                return result
            depth += 1
    return [re.sub(r"\s+as\s+" + IDENT + r"$", "", tree)]


def inline_modules(code: str):
    """Spans (start, end, name) of `mod name { ... }` blocks written inside a file."""
    spans = []
    for m in re.finditer(r"\bmod\s+(" + IDENT + r")\s*\{", code):
        depth, i = 1, m.end()
        while i < len(code) and depth:
            depth += {"{": 1, "}": -1}.get(code[i], 0)
            i += 1
        spans.append((m.start(), i, m.group(1)))
    return spans


def references(code: str):
    """Yields (path, is_reexport, inline) for every crate-relative path the code names; `inline` is
    the chain of in-file modules the path is written in (a `super` there means the file itself)."""
    spans = inline_modules(code)
    children = set(re.findall(r"\bmod\s+(" + IDENT + r")\s*;", code))

    def inline(at):
        return tuple(name for start, end, name in spans if start <= at < end)

    for m in re.finditer(r"\b(pub(?:\([a-z]+\))?\s+)?use\s+([^;]+);", code):
        reexport = m.group(1) is not None
        for path in expand_use(re.sub(r"\s+", " ", m.group(2))):
            path = path.replace(" ", "")
            head = path.split("::")[0]
            if head in children:
                path = "self::" + path
            if head in ("crate", "super", "self") or head in children:
                yield path, reexport, inline(m.start())
    without_uses = re.sub(r"\buse\s+[^;]+;", lambda u: " " * len(u.group(0)), code)
    for m in re.finditer(r"\b((?:crate|super)(?:::(?:super|" + IDENT + r"))+)", without_uses):
        yield m.group(1), False, inline(m.start())
    if children:
        child = r"\b(?<!::)((?:" + "|".join(sorted(children)) + r")(?:::" + IDENT + r")+)"
        for m in re.finditer(child, without_uses):
            yield "self::" + m.group(1), False, inline(m.start())


def resolve(path: str, here: tuple, modules: set):
    parts = path.split("::")
    if parts[0] == "crate":
        base, rest = (), parts[1:]
    else:
        base = here
        # `super` of module a::b is a; `self` is a::b itself.
        rest = parts
        while rest and rest[0] in ("super", "self"):
            if rest[0] == "super":
                base = base[:-1]
            rest = rest[1:]
    full = base + tuple(rest)
    for n in range(len(full), -1, -1):
        if full[:n] in modules:
            return full[:n]
    return ()


def sccs(nodes, edges):
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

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
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return out


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 1:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    src = Path(args[0])
    files = sorted(p for p in src.rglob("*.rs"))
    mods = {module_of(src, p): p for p in files}
    modules = set(mods)
    file_edges, room_edges = {}, {}
    for path in files:
        here = module_of(src, path)
        is_mod = path.name in ("mod.rs", "lib.rs", "main.rs")
        code = strip_comments(path.read_text())
        targets = set()
        for ref, reexport, inner in references(code):
            target = resolve(ref, here + inner, modules)
            if target == here:
                continue
            if reexport and target[: len(here)] == here:
                continue
            targets.add(target)
        file_edges[here] = targets
        if here:
            for t in targets:
                if t and t[0] != here[0]:
                    room_edges.setdefault(here[0], set()).add(t[0])
    name = lambda m: "::".join(m) or "(crate root)"
    if "--list" in sys.argv:
        for m in sorted(file_edges):
            print(f"{mods[m].relative_to(src)}: " + ", ".join(sorted(name(t) for t in file_edges[m])))
        print()
        for r in sorted(room_edges):
            print(f"room {r} -> " + ", ".join(sorted(room_edges[r])))
        print()
    bad = 0
    for comp in sccs(file_edges.keys(), file_edges):
        print("circle of files: " + " <-> ".join(str(mods[m].relative_to(src)) for m in comp))
        bad += 1
    rooms = {m[0] for m in modules if m}
    for comp in sccs(rooms, room_edges):
        print("circle of rooms: " + " <-> ".join(comp))
        bad += 1
    print(f"{src}: {len(files)} files, {len(rooms)} rooms, {bad} circles")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
