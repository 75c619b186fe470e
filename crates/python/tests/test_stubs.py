"""The type stubs (mshgnn.pyi) name what the module holds, and the wheel ships them."""

import ast
import inspect
from pathlib import Path

import mshgnn

STUB = Path(__file__).resolve().parents[1] / "mshgnn.pyi"

# Names the stub declares only for typing.
TYPING_ONLY = {"OutputColumn"}


def stub_tree():
    return ast.parse(STUB.read_text())


def public(names):
    return {n for n in names if not n.startswith("_")}


def module_names():
    """The module's public names, less the native submodule maturin's __init__.py imports from."""
    return {n for n in public(dir(mshgnn)) if not inspect.ismodule(getattr(mshgnn, n))}


def test_the_stub_names_every_public_name_of_the_module_and_no_other():
    tree = stub_tree()
    declared = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    assert declared - TYPING_ONLY == module_names()


def test_the_stub_names_every_public_member_of_each_class():
    for node in stub_tree().body:
        if not isinstance(node, ast.ClassDef) or node.name in TYPING_ONLY or node.name == "Error":
            continue
        declared = {m.name for m in node.body if isinstance(m, ast.FunctionDef)}
        cls = getattr(mshgnn, node.name)
        assert public(declared) == public(dir(cls)), node.name


def test_the_installed_package_carries_the_stub_and_py_typed():
    package = Path(inspect.getfile(mshgnn)).parent
    assert (package / "py.typed").is_file()
    stubs = list(package.glob("*.pyi"))
    assert stubs and stubs[0].read_text() == STUB.read_text()
