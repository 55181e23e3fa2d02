"""Import layering of the package: each stage imports only the layers below
it, never a sibling stage or anything above, and no two modules import each
other (directly or round a longer loop), function-level imports included."""

from __future__ import annotations

import ast
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]

# Layers from the bottom up.  A unit may import itself and any unit of a lower
# layer; a unit of the same layer (a sibling) or a higher one is forbidden.
# A module belongs to the longest unit that prefixes its name; the package
# itself is a unit of its __init__ alone, so a new top-level module must be
# given a layer here.
LAYERS: list[list[str]] = [
    ["acdc_drake.core"],
    ["acdc_drake.scene"],
    ["acdc_drake.reconstruction", "acdc_drake.perception"],
    ["acdc_drake.director", "acdc_drake.refinement", "acdc_drake.planning"],
    ["acdc_drake.control"],
    ["acdc_drake.validation"],
    ["acdc_drake.scenario"],
    ["acdc_drake.mission", "acdc_drake.mission_figures"],
    ["acdc_drake.pipeline"],
    # Command lines: the package's own and one per stage.
    ["acdc_drake.cli", "acdc_drake.reconstruction.cli", "acdc_drake.perception.cli",
     "acdc_drake.refinement.cli", "acdc_drake.planning.cli", "acdc_drake.control.cli", "acdc_drake.sweep"],
    ["acdc_drake.__main__"],
    # The package's __init__.
    ["acdc_drake"],
]


def module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def package_modules(root: Path) -> dict[str, Path]:
    """Module name -> file for every module of the package at `root`."""
    return {module_name(p, root): p for p in sorted(root.rglob("*.py"))}


def imports_of(name: str, path: Path, modules: dict[str, Path]) -> list[tuple[int, str]]:
    """(line, imported module of the package) for every import in the file,
    at any depth; `from pkg import sub` names the submodule when there is one."""
    package = name.split(".")[0]
    here = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = ".".join(here[: len(here) - node.level + 1] + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
        else:
            continue
        found += [(node.lineno, t) for t in targets if t.split(".")[0] == package]
    return found


def unit_of(module: str, units: list[str]) -> str | None:
    matches = [u for u in units if module == u or ("." in u and module.startswith(u + "."))]
    return max(matches, key=len) if matches else None


def layering_violations(root: Path, layers: list[list[str]]) -> list[str]:
    """One line per import that the layer order forbids, per module that no
    layer declares, and per import cycle."""
    level = {unit: i for i, layer in enumerate(layers) for unit in layer}
    units = list(level)
    modules = package_modules(root)
    problems = []
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for name, path in modules.items():
        unit = unit_of(name, units)
        rel = path.relative_to(root.parent)
        if unit is None:
            problems.append(f"{rel}: module {name} is in no declared layer")
            continue
        for line, target in imports_of(name, path, modules):
            target_unit = unit_of(target, units)
            if target in modules and target != name:
                graph[name].add(target)
            if target_unit is None or target_unit == unit:
                continue
            if level[target_unit] > level[unit]:
                problems.append(f"{rel}:{line}: imports {target} from a higher layer ({unit} -> {target_unit})")
            elif level[target_unit] == level[unit]:
                problems.append(f"{rel}:{line}: imports {target} from a sibling stage ({unit} -> {target_unit})")
    for cycle in import_cycles(graph):
        problems.append("import cycle among " + ", ".join(cycle))
    return problems


def import_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return components


def test_package_imports_follow_the_layer_order():
    problems = layering_violations(REPO_ROOT / "acdc_drake", LAYERS)
    assert not problems, "\n".join(problems)


def test_checker_finds_backward_imports_sibling_imports_and_cycles(tmp_path):
    pkg = tmp_path / "pkg"
    files = {
        "__init__.py": "",
        "low/__init__.py": "",
        "low/a.py": "def f():\n    from pkg.high.b import g\n",
        "low/c.py": "from . import d\n",
        "low/d.py": "import pkg.low.c\n",
        "mid1/__init__.py": "",
        "mid1/x.py": "from pkg.low import a\nfrom pkg.mid2 import y\n",
        "mid2/__init__.py": "",
        "mid2/y.py": "",
        "high/__init__.py": "",
        "high/b.py": "from ..low.a import f\n",
        "stray.py": "",
    }
    for rel, text in files.items():
        (pkg / rel).parent.mkdir(parents=True, exist_ok=True)
        (pkg / rel).write_text(text)
    layers = [["pkg.low"], ["pkg.mid1", "pkg.mid2"], ["pkg.high"], ["pkg"]]
    problems = layering_violations(pkg, layers)
    assert any("pkg/low/a.py:2: imports pkg.high.b from a higher layer" in p for p in problems), problems
    assert any("pkg/mid1/x.py:2: imports pkg.mid2.y from a sibling stage" in p for p in problems), problems
    assert "import cycle among pkg.low.c, pkg.low.d" in problems
    assert "import cycle among pkg.high.b, pkg.low.a" in problems
    assert not any("pkg/high/b.py" in p and "layer" in p for p in problems)
    assert not any("pkg/mid1/x.py:1" in p for p in problems)
    assert "pkg/stray.py: module pkg.stray is in no declared layer" in problems
    # With no backward import, sibling import or cycle, nothing is reported.
    (pkg / "low/a.py").write_text("")
    (pkg / "low/d.py").write_text("")
    (pkg / "mid1/x.py").write_text("from pkg.low import a\n")
    (pkg / "stray.py").unlink()
    assert layering_violations(pkg, layers) == []
