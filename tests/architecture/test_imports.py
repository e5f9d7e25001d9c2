"""The package's architecture as a test: every import of every module (also those inside
functions) is read from the source, and the layering rule of the README's "Architecture" section
is checked, with no import cycle between modules.

The rule (a layer may import only the layers listed for it; nothing imports ``app`` but
``__main__``; no module uses another module's private names, those with a leading underscore):

    core      -> (nothing of pysim)
    wmr       -> core
    climb     -> core, wmr (robot descriptions feed the cart's parameters)
    modelica  -> core, climb
    fmi       -> core, climb, wmr
    native    -> core, climb, fmi         (the compiled climb engine on the FMUs' C code)
    backends  -> core, climb, modelica, fmi, native
    studies   -> core, climb, backends
    api       -> core, climb, wmr, backends, studies
    pysim     -> api, core               (the package's __init__: the public API, the version)
    app       -> everything but __main__
    __main__  -> app
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from conftest import ROOT

RULE = {
    "core": set(),
    "wmr": {"core"},
    "climb": {"core", "wmr"},
    "modelica": {"core", "climb"},
    "fmi": {"core", "climb", "wmr"},
    "native": {"core", "climb", "fmi"},
    "backends": {"core", "climb", "modelica", "fmi", "native"},
    "studies": {"core", "climb", "backends"},
    "api": {"core", "climb", "wmr", "backends", "studies"},
    "pysim": {"api", "core"},
    "app": {"core", "climb", "wmr", "modelica", "fmi", "native", "backends", "studies", "api", "pysim"},
    "__main__": {"app"},
}


def modules(pkg_dir: Path) -> dict[str, Path]:
    """Dotted module name -> file, for every module of the package in pkg_dir."""
    out = {}
    for path in sorted(pkg_dir.rglob("*.py")):
        parts = list(path.relative_to(pkg_dir.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def imports(mods: dict[str, Path], top: str) -> dict[str, set[str]]:
    """Module -> the package's modules it imports anywhere in its source (relative imports
    resolved; ``from X import name`` counts as importing X.name when that is a module)."""
    graph = {}
    for name, path in mods.items():
        is_pkg = path.name == "__init__.py"
        package = name.split(".") if is_pkg else name.split(".")[:-1]
        found = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package[:len(package) - node.level + 1]
                    mod = ".".join(base + ([node.module] if node.module else []))
                else:
                    mod = node.module or ""
                targets = [f"{mod}.{a.name}" if f"{mod}.{a.name}" in mods else mod for a in node.names]
            else:
                continue
            for t in targets:
                while t and t not in mods and "." in t:      # import pysim.x.y.name -> pysim.x.y
                    t = t.rsplit(".", 1)[0]
                if t in mods and (t == top or t.startswith(top + ".")) and t != name:
                    found.add(t)
        graph[name] = found
    return graph


def layer(module: str, top: str) -> str:
    parts = module.split(".")
    return top if len(parts) == 1 else parts[1]


def violations(graph: dict[str, set[str]], top: str) -> list[str]:
    bad = []
    for mod, targets in graph.items():
        src = layer(mod, top)
        for t in targets:
            dst = layer(t, top)
            if dst != src and dst not in RULE.get(src, set()):
                bad.append(f"{mod} imports {t} ({src} may import {', '.join(sorted(RULE.get(src, ()))) or 'nothing'})")
    return bad


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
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

    for v in graph:
        if v not in index:
            visit(v)
    return out


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def private_uses(mods: dict[str, Path], top: str) -> list[str]:
    """Uses of another module's private names (a leading underscore): ``from X import _name`` and
    ``X._name`` where X is a module of the package imported under a name (``from . import X``,
    ``import pysim.X as Y``).  A module's private names are its own business."""
    bad = []
    for name, path in mods.items():
        is_pkg = path.name == "__init__.py"
        package = name.split(".") if is_pkg else name.split(".")[:-1]
        aliases = {}                                   # local name -> module of the package
        tree = ast.parse(path.read_text(), str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    mod = ".".join(package[:len(package) - node.level + 1] + ([node.module] if node.module else []))
                else:
                    mod = node.module or ""
                if not (mod == top or mod.startswith(top + ".")):
                    continue
                for a in node.names:
                    full = f"{mod}.{a.name}"
                    if full in mods:
                        aliases[a.asname or a.name] = full
                    elif _private(a.name) and mod != name:
                        bad.append(f"{name} imports the private name {a.name} of {mod}")
            elif isinstance(node, ast.Import):
                for a in node.names:
                    if a.name in mods and a.asname:
                        aliases[a.asname] = a.name
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and _private(node.attr)
                    and aliases.get(node.value.id, name) != name):
                bad.append(f"{name} uses the private name {node.attr} of {aliases[node.value.id]}")
    return bad


def check(pkg_dir: Path) -> list[str]:
    top = pkg_dir.name
    mods = modules(pkg_dir)
    graph = imports(mods, top)
    unknown = sorted({layer(m, top) for m in mods} - set(RULE))
    return ([f"layer {u} has no rule" for u in unknown] + violations(graph, top)
            + [f"import cycle: {' -> '.join(c)}" for c in cycles(graph)] + private_uses(mods, top))


def test_the_package_follows_the_layering_rule_without_cycles():
    problems = check(ROOT / "pysim")
    assert not problems, "\n".join(problems)


def test_the_walk_sees_imports_inside_functions():
    graph = imports(modules(ROOT / "pysim"), "pysim")
    assert "pysim.modelica.backend" in graph["pysim.backends"]       # imported inside _modelica()
    assert "pysim.climb.simulate" in graph["pysim.climb.backend"]


def _fake_package(tmp_path: Path, files: dict[str, str]) -> Path:
    pkg = tmp_path / "pysim"
    for rel, text in files.items():
        path = pkg / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    for folder in {p.parent for p in pkg.rglob("*.py")} | {pkg}:
        (folder / "__init__.py").touch()
    return pkg


@pytest.mark.parametrize("files, expected", [
    # a cycle through an import inside a function (as report -> cli -> report once was)
    ({"app/a.py": "def f():\n    from .b import g\n", "app/b.py": "from . import a\n"}, "import cycle"),
    # a lower layer importing a higher one (as wmr.forklift -> fmusim once did)
    ({"wmr/forklift.py": "def f():\n    from ..fmi.run import X\n", "fmi/run.py": "X = 1\n"}, "wmr.forklift imports"),
    # core must import nothing of the package
    ({"core/errors.py": "from ..climb import model\n", "climb/model.py": ""}, "core.errors imports"),
    # nothing imports app
    ({"climb/sweep.py": "from pysim.app.cli import main\n", "app/cli.py": "def main(): pass\n"}, "climb.sweep imports"),
    # another module's private names (as freesim once imported simulate._advance)
    ({"climb/a.py": "from .b import _advance\n", "climb/b.py": "_advance = 1\n"}, "imports the private name _advance"),
    ({"fmi/a.py": "from ..climb import b\nx = b._check_case\n", "climb/b.py": "_check_case = 1\n"},
     "uses the private name _check_case"),
])
def test_the_check_fails_on_a_cycle_or_a_broken_rule(tmp_path, files, expected):
    problems = check(_fake_package(tmp_path, files))
    assert any(expected in p for p in problems), problems
