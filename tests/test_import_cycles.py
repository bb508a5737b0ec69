"""The import graph of heligym has no circles (issue 25): every import, top-level or inside a
function, of every module, between the modules of the package; an import under
``if TYPE_CHECKING:`` (annotations only, never run) does not count. Each module of a former
circle has its home one way round: ``envs.registration`` -> ``envs.task`` (the task registry
lives in ``task``), ``analysis.plots`` -> ``analysis.gust`` (``plot_gust_response`` lives beside
the ``GustResponse`` it draws)."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# circles not yet removed, each with its owner's change (remove the entry with it)
KNOWN: set[frozenset[str]] = set()  # none left: every circle of issue 25 has a home one way round


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted((ROOT / "heligym").rglob("*.py")):
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    """ids of the import nodes inside ``if TYPE_CHECKING:`` blocks."""
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skip |= {id(n) for b in node.body for n in ast.walk(b)}
    return skip


def _targets(mod: str, path: Path) -> list[str]:
    package = mod if path.name == "__init__.py" else mod.rpartition(".")[0]
    tree = ast.parse(path.read_text(), str(path))
    skip = _type_checking_nodes(tree)
    out = []
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = ".".join(base[: len(base) - (node.level - 1)] + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            out.append(base)
            out += [f"{base}.{a.name}" for a in node.names]  # "from . import x": x may be a module
    return out


def import_graph() -> dict[str, set[str]]:
    mods = _modules()

    def resolve(target: str) -> str | None:
        parts = target.split(".")
        for k in range(len(parts), 0, -1):
            if ".".join(parts[:k]) in mods:
                return ".".join(parts[:k])
        return None

    graph = {m: set() for m in mods}
    for mod, path in mods.items():
        for t in _targets(mod, path):
            r = resolve(t)
            # a package's own modules import their __init__ on the way: not an edge of the graph
            if r is not None and r != mod and not mod.startswith(r + "."):
                graph[mod].add(r)
    return graph


def circles(graph: dict[str, set[str]]) -> list[frozenset[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = set()
            while True:
                w = stack.pop()
                on.discard(w)
                comp.add(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(frozenset(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return out


def test_heligym_imports_have_no_circles():
    found = set(circles(import_graph()))
    assert found <= KNOWN, "import circles: " + "; ".join(" <-> ".join(sorted(c)) for c in found - KNOWN)


def test_the_former_circles_go_one_way():
    g = import_graph()
    assert "heligym.envs.task" in g["heligym.envs.registration"]
    assert "heligym.envs.registration" not in g["heligym.envs.task"]
    assert "heligym.analysis.gust" in g["heligym.analysis.plots"]
    assert "heligym.analysis.plots" not in g["heligym.analysis.gust"]


def test_the_checker_sees_a_circle():
    g = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert circles(g) == [frozenset({"a", "b", "c"})]
