"""The add-on's layers point one way. A static scan of every import in addon/hyojo (at the top of a
module or inside a function) finds no cycle between modules, and no module imports a layer above
its own: core and native < blender and locale < api < editor < blender_classes < jobs and cli.
Runs in plain Python and in Blender; inside Blender every module is also imported for real."""
import ast
import importlib
import os
import sys

import pytest

ADDON = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "addon")
PACKAGE = os.path.join(ADDON, "hyojo")
# The first matching prefix gives a module's layer; a module may import its own layer and lower.
LAYERS = [("hyojo.core", 0), ("hyojo.native", 0), ("hyojo._native", 0), ("hyojo.blender_classes", 4),
          ("hyojo.blender", 1), ("hyojo.locale", 1), ("hyojo.api", 2), ("hyojo.editor", 3), ("hyojo.jobs", 5),
          ("hyojo.cli", 5), ("hyojo", 4)]
# Scripts that run when imported (Blender runs them with --python); the import scan still reads them.
SCRIPTS = {"hyojo.jobs.animate_job", "hyojo.jobs.render_job"}


def layer(module):
    return next(rank for prefix, rank in LAYERS if module == prefix or module.startswith(prefix + "."))


def modules():
    """{dotted name: path} of every Python module of the add-on (packages by their __init__.py)."""
    found = {}
    for root, dirs, files in os.walk(PACKAGE):
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        for name in files:
            if name.endswith(".py"):
                parts = os.path.relpath(os.path.join(root, name), ADDON)[:-3].split(os.sep)
                found[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = os.path.join(root, name)
    return found


def imports(module, path, known):
    """The add-on modules that `module` imports anywhere in its source (its own packages left out:
    a package's __init__ importing its children is how packages work, not a cycle)."""
    is_package = path.endswith("__init__.py")
    base = module.split(".") if is_package else module.split(".")[:-1]
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read(), path)
    targets = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            package = base[:len(base) - node.level + 1] if node.level else []
            parent = ".".join(package + ([node.module] if node.module else []))
            for a in node.names:
                targets.add(parent + "." + a.name if parent + "." + a.name in known else parent)
    return {t for t in targets if t in known and not module.startswith(t + ".") and t != module}


def graph():
    known = modules()
    return {m: imports(m, p, known) for m, p in known.items()}


def test_no_module_imports_a_higher_layer():
    wrong = sorted("%s (layer %d) imports %s (layer %d)" % (m, layer(m), t, layer(t))
                   for m, targets in graph().items() for t in targets if layer(t) > layer(m))
    assert not wrong, "\n".join(wrong)


def test_api_never_reaches_the_editor():
    """Through any chain of imports: the operators call api, never the other way round."""
    g = graph()
    reached = set()
    todo = [m for m in g if m == "hyojo.api" or m.startswith("hyojo.api.")]
    while todo:
        for t in g[todo.pop()] - reached:
            reached.add(t)
            todo.append(t)
    assert not sorted(t for t in reached if t.startswith("hyojo.editor"))


def test_no_import_cycles():
    g = graph()
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []

    def visit(v):  # Tarjan's strongly connected components
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in g[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while not component or component[-1] != v:
                component.append(stack.pop())
                on_stack.discard(component[-1])
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in sorted(g):
        if v not in index:
            visit(v)
    assert not cycles, "import cycles: %s" % cycles


def test_every_module_imports_in_blender():
    pytest.importorskip("bpy")
    if ADDON not in sys.path:
        sys.path.insert(0, ADDON)
    for name in sorted(set(modules()) - SCRIPTS):
        importlib.import_module(name)
