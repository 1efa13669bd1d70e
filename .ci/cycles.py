"""File-level import cycles within each crate (docs/architecture.md, "No import cycles").

A file depends on another where it names an item of the other's module: a `use` or a path
`crate::a::b`, `super::x`, `self::x` (tests modules and doc comments aside). The edges between a
module and its own submodules are left out: a parent's `mod child;` and re-exports, and a
child's `super::` items, are how one module is split over files, not a dependency between two.
Prints each cycle and exits 1 if there is one.

It also checks the documented order of dea-analysis's modules (docs/architecture.md, the
bullets of "## dea-analysis"): each module uses only those listed before it.
"""

import re
import sys
from pathlib import Path

ROOTS = sorted(Path("crates").glob("*/src")) + [Path("xtask/src"), Path("python/src")]


def module_of(src: Path, f: Path) -> tuple:
    parts = list(f.relative_to(src).with_suffix("").parts)
    if parts[-1] in ("lib", "main", "mod"):
        parts = parts[:-1]
    return tuple(parts)


def strip(text: str) -> str:
    """The code without comments, strings and `#[cfg(test)]` modules."""
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r'"(?:\\.|[^"\\])*"', '""', text)
    out, i = [], 0
    for m in re.finditer(r"#\[cfg\(test\)\]\s*mod\s+\w+\s*\{", text):
        if m.start() < i:
            continue
        out.append(text[i:m.start()])
        depth, j = 1, m.end()
        while j < len(text) and depth:
            depth += {"{": 1, "}": -1}.get(text[j], 0)
            j += 1
        i = j
    out.append(text[i:])
    return "".join(out)


def paths_in(code: str):
    """Every path that starts at crate, super or self, with use-groups expanded one level."""
    for m in re.finditer(r"\b(crate|super|self)((?:::\w+)+)(?:::\{([^}]*)\})?", code):
        head = [m.group(1)] + [p for p in m.group(2).split("::") if p]
        if m.group(3):
            for item in m.group(3).split(","):
                item = item.strip().split(" as ")[0].split("::")
                if item and item[0]:
                    yield head + item
        else:
            yield head


def resolve(path, here: tuple):
    start = path[0]
    rest = path[1:]
    if start == "crate":
        base = ()
    elif start == "self":
        base = here
    else:
        base = here
        while rest is not None and start == "super":
            base = base[:-1]
            if rest and rest[0] == "super":
                rest = rest[1:]
            else:
                break
    return base + tuple(rest)


def check(src: Path) -> list:
    files = {module_of(src, f): f for f in src.rglob("*.rs")}
    edges = {m: set() for m in files}
    for here, f in files.items():
        # A file that is not a mod.rs/lib.rs is the module itself; `super` is its parent.
        code = strip(f.read_text())
        for p in paths_in(code):
            target = resolve(p, here)
            # The longest module prefix that is a file.
            while target and target not in files:
                target = target[:-1]
            if target == here:
                continue
            # A module and its ancestors or descendants are one unit.
            if target[: len(here)] == here or here[: len(target)] == target:
                continue
            edges[here].add(target)
    cycles, seen = [], set()
    def walk(node, stack, on):
        for nxt in sorted(edges[node]):
            if nxt in on:
                cyc = tuple(stack[stack.index(nxt):])
                key = frozenset(cyc)
                if key not in seen:
                    seen.add(key)
                    cycles.append([str(files[m]) for m in cyc])
            elif nxt not in done:
                on.add(nxt)
                stack.append(nxt)
                walk(nxt, stack, on)
                stack.pop()
                on.discard(nxt)
        done.add(node)
    done = set()
    for m in sorted(files):
        if m not in done:
            walk(m, [m], {m})
    return cycles


def documented_order(crate: str) -> list:
    """The top-level modules in the order of the crate's section of docs/architecture.md."""
    text = Path("docs/architecture.md").read_text()
    section = text.split(f"## {crate}\n", 1)[1].split("\n## ", 1)[0]
    return [m.group(1) for m in re.finditer(r"^- `(\w+)`", section, flags=re.M)]


def order_violations(crate: str) -> list:
    src = Path("crates") / crate / "src"
    files = {module_of(src, f): f for f in src.rglob("*.rs")}
    order = documented_order(crate)
    pos = {m: i for i, m in enumerate(order)}
    found = []
    for here, f in files.items():
        if not here or here[0] not in pos:
            continue
        for p in paths_in(strip(f.read_text())):
            target = resolve(p, here)
            if target and target[0] in pos and pos[target[0]] > pos[here[0]]:
                found.append(f"{f} uses `{target[0]}`, listed after `{here[0]}`")
    return sorted(set(found))


def main():
    found = []
    for src in ROOTS:
        if src.exists():
            found += check(src)
    for cyc in found:
        print("cycle: " + " -> ".join(cyc + [cyc[0]]))
    order = order_violations("dea-analysis")
    for v in order:
        print("module order (docs/architecture.md): " + v)
    if found or order:
        sys.exit(1)
    print("cycles: none; dea-analysis's modules in their documented order")


if __name__ == "__main__":
    main()
