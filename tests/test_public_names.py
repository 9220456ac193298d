"""Every module says what it exports (issue 35, item 1): an ``__all__`` naming each public
function, class and constant it defines, and nothing it does not define; names that are not
part of the interface start with an underscore."""

import ast
import importlib
from pathlib import Path

import pytest

import windshear

ROOT = Path(windshear.__file__).parent
MODULES = sorted(p for p in ROOT.rglob("*.py") if p.name != "__main__.py")


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _defined(tree) -> set:
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return {n for n in names if not n.startswith("_")}


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_each_module_exports_what_it_defines(path):
    tree = ast.parse(path.read_text())
    defined = _defined(tree)
    if path.name == "__init__.py" and not defined:
        return  # a package's docstring only
    module = importlib.import_module(_module_name(path))
    exported = getattr(module, "__all__", None)
    assert exported is not None, f"{path.name}: no __all__"
    assert len(exported) == len(set(exported)), f"{path.name}: a name twice in __all__"
    missing = [name for name in exported if not hasattr(module, name)]
    assert missing == [], f"{path.name}: __all__ names what it does not have: {missing}"
    if path.name != "__init__.py":
        assert defined <= set(exported), f"{path.name}: public but not exported: " \
                                         f"{sorted(defined - set(exported))}"
