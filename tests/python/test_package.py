"""The package: stubs that match the module, docstrings, the build-tree layout."""
import ast
import pathlib

import bubbles
import bubbles._core as core

STUB = pathlib.Path(bubbles.__file__).with_name("_core.pyi")


def stub_names():
    tree = ast.parse(STUB.read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return names


def test_stubs_name_every_binding_and_nothing_else():
    runtime = {n for n in dir(core) if not n.startswith("_")}
    stubs = {n for n in stub_names() if n not in ("ArrayLike", "F64", "I32", "Observer")}
    assert runtime - stubs == set(), "bindings missing from _core.pyi"
    assert stubs - runtime == set(), "names in _core.pyi that the module does not have"


def test_every_function_has_a_docstring_beyond_its_signature():
    for name in dir(core):
        obj = getattr(core, name)
        if callable(obj) and not isinstance(obj, type) and not name.startswith("_"):
            lines = [ln for ln in (obj.__doc__ or "").splitlines() if ln.strip()]
            assert len(lines) >= 2, f"{name} has no docstring"


def test_package_reexports_the_module():
    assert bubbles.surface is core.surface and bubbles.Error is core.Error
    assert issubclass(bubbles.IoError, OSError) and issubclass(bubbles.InvalidCell, ValueError)
    assert (pathlib.Path(bubbles.__file__).parent / "py.typed").exists()


def _runtime_defaults(function):
    """Keyword defaults from pybind11's signature line (`name: type = value, ...`)."""
    import re
    line = function.__doc__.splitlines()[0]
    out = {}
    for name, value in re.findall(r"(\w+): [\w.\[\]]+ = ([^,)]+)", line):
        out[name] = ast.literal_eval(value)
    return out


def _stub_defaults(name, cls=None):
    tree = ast.parse(STUB.read_text())
    body = tree.body
    if cls:
        body = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == cls).body
    f = next(n for n in body if isinstance(n, ast.FunctionDef) and n.name == name)
    args = f.args.args[len(f.args.args) - len(f.args.defaults):]
    return {a.arg: ast.literal_eval(d) for a, d in zip(args, f.args.defaults)}


def test_stub_surface_keyword_defaults_are_the_modules():
    # The module takes them from a default-constructed SurfaceOptions; the stubs must follow.
    for runtime, stub in ((core.surface, _stub_defaults("surface")),
                          (core.vertex_roles, _stub_defaults("vertex_roles")),
                          (core.Simulation.surfaces, _stub_defaults("surfaces", "Simulation"))):
        defaults = _runtime_defaults(runtime)
        assert "adaptive" in defaults and "sliver_edge_ratio" in defaults
        assert stub == defaults, runtime.__name__
