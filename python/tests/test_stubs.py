"""The stubs match the module: every public name of the extension is declared in the .pyi and
listed in __all__, and every name in __all__ exists."""

import ast
import inspect
from pathlib import Path

import obtea_rs
from obtea_rs import _obtea_rs

STUB = Path(__file__).resolve().parents[1] / "obtea_rs" / "_obtea_rs.pyi"


def stub_tree() -> ast.Module:
    return ast.parse(STUB.read_text())


def declared(body) -> dict[str, ast.AST]:
    out = {}
    for node in body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            out[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = node
        elif isinstance(node, ast.Assign):
            for t in node.targets:
                if isinstance(t, ast.Name):
                    out[t.id] = node
    return out


def public(names):
    return {n for n in names if not n.startswith("_") or n == "__version__"}


def test_every_extension_name_is_in_the_stub_and_all():
    names = public(dir(_obtea_rs))
    stub = declared(stub_tree().body)
    assert names - set(stub) == set(), "missing from _obtea_rs.pyi"
    assert names - set(obtea_rs.__all__) == set(), "missing from obtea_rs.__all__"
    assert set(obtea_rs.__all__) - names == set(), "__all__ names something the extension lacks"
    for n in obtea_rs.__all__:
        assert getattr(obtea_rs, n) is getattr(_obtea_rs, n)


def test_stub_declares_nothing_the_extension_lacks():
    aliases = {"StateLike", "ActionReturn"}
    stub = set(declared(stub_tree().body)) - aliases
    assert stub - public(dir(_obtea_rs)) == set()


def test_class_members_match():
    stub = declared(stub_tree().body)
    for name, node in stub.items():
        if not isinstance(node, ast.ClassDef) or issubclass(getattr(_obtea_rs, name), BaseException):
            continue
        cls = getattr(_obtea_rs, name)
        members = {n for n in dir(cls) if not n.startswith("_")}
        in_stub = {n for n in declared(node.body) if not n.startswith("_")}
        assert members - in_stub == set(), f"{name}: members missing from the stub"
        assert in_stub - members == set(), f"{name}: stub declares members the class lacks"


def test_function_signatures_match():
    stub = declared(stub_tree().body)
    for name, node in stub.items():
        if isinstance(node, ast.FunctionDef):
            sig = inspect.signature(getattr(_obtea_rs, name))
            args = node.args
            stub_params = [a.arg for a in args.posonlyargs + args.args + args.kwonlyargs]
            assert list(sig.parameters) == stub_params, name


def test_py_typed_is_shipped():
    assert (Path(obtea_rs.__file__).parent / "py.typed").exists()
