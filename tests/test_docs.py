"""Documentation of the public Python API: every parameter documented, units given.

For each public function, class and method of the thin modules (``dany.fuzzy``,
``dany.control``, ``dany.zmp``, ``dany.trajectory``, ``dany.kinematics``, ``dany.sim``):

- it has a docstring: the Python wrapper's own, or, for what comes from the extension
  ``dany._dany``, the one in the type stub ``_dany.pyi`` (what editors show);
- every parameter of its runtime signature is listed in the numpydoc ``Parameters``
  section (a class's constructor parameters in the class docstring), and the section lists
  no parameter that does not exist;
- every number-like parameter (``float``, ``array_like``, ``sequence of float``) says its
  unit in brackets, e.g. ``[m]``, ``[N m]``, or says it is a pure number (``[-]``,
  "dimensionless", a coefficient, fraction, ratio or multiple).

The signatures are read from the objects at runtime (``inspect.signature``), so a
parameter added in Rust without documentation makes this test fail.

A small example script using the public API is also type-checked with mypy against the
stubs (``tests/typing_example.py``).
"""

from __future__ import annotations

import ast
import importlib
import inspect
import pathlib
import re
import subprocess
import sys
from typing import Any

import dany
import dany._dany as ext
import pytest

MODULES = [
    "dany.config",
    "dany.design",
    "dany.firmware",
    "dany.robot",
    "dany.sweep",
    "dany.tune",
    "dany.fuzzy",
    "dany.control",
    "dany.zmp",
    "dany.trajectory",
    "dany.kinematics",
    "dany.models",
    "dany.sim",
    "dany.walk",
    "dany.walk_sagittal",
]
STUB = pathlib.Path(dany.__file__).with_name("_dany.pyi")
HERE = pathlib.Path(__file__).parent

# A unit in brackets ([m], [rad/s], [N m], [-]), or a word for a pure number (a friction
# coefficient, a fraction of a length, a multiple of a period, "dimensionless").
UNIT = re.compile(r"\[[^\]]+\]|dimensionless|coefficient|fraction|ratio|multiple", re.IGNORECASE)
NUMBER_TYPE = re.compile(r"\bfloat\b|array_like", re.IGNORECASE)


# --- reading docstrings ---------------------------------------------------------------


def _stub_docs() -> dict[str, Any]:
    """Docstrings of the stub: {function: doc, class: {"": class doc, method: doc}}."""
    tree = ast.parse(STUB.read_text(encoding="utf-8"))
    docs: dict[str, Any] = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            # with @overload, the docstring sits on one of the overloads
            doc = ast.get_docstring(node)
            if doc or node.name not in docs:
                docs[node.name] = doc
        elif isinstance(node, ast.ClassDef):
            members: dict[str, str | None] = {"": ast.get_docstring(node)}
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    doc = ast.get_docstring(item)
                    if doc or item.name not in members:
                        members[item.name] = doc
            docs[node.name] = members
    return docs


STUB_DOCS = _stub_docs()


def _is_extension(obj: Any) -> bool:
    return getattr(obj, "__module__", None) == ext.__name__


def numpydoc_parameters(doc: str) -> dict[str, str]:
    """The ``Parameters`` section of a numpydoc docstring: {name: "type + description"}.

    ``a, b : float`` documents both ``a`` and ``b``; ``*args`` / ``**kwargs`` are listed
    without their stars.
    """
    lines = inspect.cleandoc(doc).splitlines()
    params: dict[str, str] = {}
    inside = False
    current: list[str] = []
    for i, line in enumerate(lines):
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        is_header = line.strip() and re.fullmatch(r"-{3,}", nxt.strip() or "") is not None
        if is_header:
            inside = line.strip() == "Parameters"
            current = []
            continue
        if not inside or re.fullmatch(r"-{3,}", line.strip()):
            continue
        if line and not line[0].isspace():
            names, _, kind = line.partition(" : ")
            current = [n.strip().lstrip("*") for n in names.split(",") if n.strip()]
            for n in current:
                params[n] = kind.strip()
        elif current and line.strip():
            for n in current:
                params[n] += " " + line.strip()
    return params


def _doc_of_member(cls: type, name: str) -> str | None:
    """The docstring of ``cls.name``: Python's where defined in Python, else the stub's."""
    for klass in cls.__mro__:
        if name in vars(klass):
            if klass is object:
                return None
            if _is_extension(klass):
                return STUB_DOCS.get(klass.__name__, {}).get(name)
            return inspect.getdoc(vars(klass)[name])
    return None


def _doc_of(obj: Any) -> str | None:
    if _is_extension(obj):
        entry = STUB_DOCS.get(obj.__name__)
        return entry.get("") if isinstance(entry, dict) else entry
    return inspect.getdoc(obj)


def _parameters(func: Any) -> list[str]:
    try:
        sig = inspect.signature(func)
    except (TypeError, ValueError):  # pragma: no cover - every public callable has one
        return ["<no signature>"]
    return [p for p in sig.parameters if p not in ("self", "cls")]


# --- what to check ----------------------------------------------------------------------


def public_api() -> list[tuple[str, Any, str | None, list[str]]]:
    """(qualified name, object, docstring, parameters) for every public callable."""
    items = []
    for modname in MODULES:
        mod = importlib.import_module(modname)
        for name in mod.__all__:
            obj = getattr(mod, name)
            qual = f"{modname}.{name}"
            if inspect.isclass(obj):
                items.append((qual, obj, _doc_of(obj), _parameters(obj)))
                for attr in sorted(dir(obj)):
                    if attr.startswith("_"):
                        continue
                    static = inspect.getattr_static(obj, attr)
                    doc = _doc_of_member(obj, attr)
                    if isinstance(static, property) or type(static).__name__ == "getset_descriptor":
                        items.append((f"{qual}.{attr}", static, doc, []))
                    elif callable(getattr(obj, attr)):
                        items.append((f"{qual}.{attr}", getattr(obj, attr), doc, _parameters(getattr(obj, attr))))
            elif callable(obj):
                items.append((qual, obj, _doc_of(obj), _parameters(obj)))
    return items


API = public_api()
IDS = [item[0] for item in API]


def test_the_api_is_found():
    names = set(IDS)
    for expected in (
        "dany.fuzzy.FuzzyPD.step",
        "dany.control.PID",
        "dany.zmp.from_sensors",
        "dany.zmp.SupportPolygon.margin",
        "dany.trajectory.Gait.grid",
        "dany.kinematics.LegGeometry.ik",
        "dany.sim.Simulation.run",
        "dany.sim.Simulation.push",
    ):
        assert expected in names
    assert len(API) > 100


@pytest.mark.parametrize(("name", "obj", "doc", "params"), API, ids=IDS)
def test_documented(name: str, obj: Any, doc: str | None, params: list[str]) -> None:
    assert doc and doc.strip(), f"{name} has no docstring"
    if not params:
        return
    documented = numpydoc_parameters(doc)
    missing = [p for p in params if p not in documented]
    assert not missing, f"{name}: parameters {missing} are not in its docstring's Parameters section"
    extra = [p for p in documented if p not in params]
    assert not extra, f"{name}: its docstring documents {extra}, which it does not take"
    no_unit = [p for p in params if NUMBER_TYPE.search(documented[p]) and not UNIT.search(documented[p])]
    assert not no_unit, f"{name}: parameters {no_unit} are numbers without a unit ([m], [s], [-], ...)"


# --- the parser itself, on a known docstring -------------------------------------------


def test_numpydoc_parser():
    doc = """Summary.

    Parameters
    ----------
    a, b : float
        Lengths in [m],
        continued.
    *args
        More.

    Returns
    -------
    c : float
        Not a parameter.
    """
    got = numpydoc_parameters(doc)
    assert set(got) == {"a", "b", "args"}
    assert "[m]" in got["a"] and "continued" in got["b"]


# --- the package's shape ---------------------------------------------------------------


def test_submodules_are_attributes_of_the_package():
    for modname in MODULES:
        short = modname.split(".")[1]
        assert getattr(dany, short) is importlib.import_module(modname)
        assert short in dany.__all__
    assert dany.fuzzy.FuzzyPD is ext.FuzzyPD
    assert issubclass(dany.DanyError, ValueError)


@pytest.mark.parametrize("modname", MODULES)
def test_import_in_a_fresh_interpreter(modname: str) -> None:
    subprocess.run([sys.executable, "-c", f"import {modname}"], check=True)


def test_stub_defaults_are_the_runtime_defaults():
    """Stub defaults written as ``...`` (Rust constants) are given in the docstrings: check them."""
    assert ext.FuzzyPD().params == {
        "ge": 50.0, "gr": 0.5, "gu": 0.006, "l": 1.0, "dt": 0.01, "theta": 0.3, "inc": 0.0005, "restart": False,
    }  # fmt: skip
    # One source of defaults: Gait() is the walk's gait, FuzzyPD() the [fuzzy_pd] gains.
    gait = dany.config.defaults()["gait"]
    assert ext.Gait().params == gait
    assert gait["hip_height"] == 0.19 and gait["lateral_shift"] == 1.5 and gait["steps"] == 10
    fuzzy = dany.config.defaults()["fuzzy_pd"]
    assert {k: ext.FuzzyPD().params[k] for k in fuzzy} == fuzzy
    g = ext.LegGeometry()
    assert (g.hip_y, g.thigh, g.shank, g.ankle_height) == (0.04, 0.095, 0.095, 0.03)
    assert list(ext.BipedMassModel().masses) == [0.5, 0.2, 0.15, 0.15, 0.2, 0.15, 0.15]


# --- static typing of a user script ----------------------------------------------------


def test_example_script_type_checks():
    api = pytest.importorskip("mypy.api")
    script = HERE / "typing_example.py"
    out, err, status = api.run([str(script), "--strict", "--no-incremental", "--cache-dir=/dev/null"])
    assert status == 0, out + err


def test_example_script_runs():
    subprocess.run([sys.executable, str(HERE / "typing_example.py")], check=True)


def test_stubs_match_the_extension():
    """``mypy.stubtest`` (as in ``.ci/run``): the stub describes the compiled module exactly."""
    stubtest = pytest.importorskip("mypy.stubtest")
    root = HERE.parent
    args = ["dany._dany", "--mypy-config-file", str(root / "pyproject.toml")]
    allowlist = root / ".ci" / "stubtest-allowlist.txt"
    if allowlist.exists():
        args += ["--allowlist", str(allowlist)]
    result = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", *args], capture_output=True, text=True, cwd=root, check=False
    )
    assert stubtest is not None and result.returncode == 0, result.stdout + result.stderr


def test_the_extensions_docstrings_are_the_stubs() -> None:
    """help() shows what the stubs say: every function's, class's and stubbed method's
    docstring at run time equals its docstring in _dany.pyi (written into the bindings'
    doc comments by scripts/sync_docstrings.py)."""
    import ast
    import inspect

    tree = ast.parse(STUB.read_text())
    differ = []
    for node in tree.body:
        if isinstance(node, ast.FunctionDef | ast.ClassDef) and (doc := ast.get_docstring(node)):
            if inspect.getdoc(getattr(ext, node.name)) != inspect.cleandoc(doc):
                differ.append(node.name)
        if isinstance(node, ast.ClassDef):
            for m in node.body:
                if isinstance(m, ast.FunctionDef) and not m.name.startswith("__") and (doc := ast.get_docstring(m)):
                    runtime = inspect.getdoc(getattr(getattr(ext, node.name), m.name))
                    if runtime != inspect.cleandoc(doc):
                        differ.append(f"{node.name}.{m.name}")
    assert not differ, f"run `python scripts/sync_docstrings.py`: {differ}"


def _stub_signatures() -> dict[str, list[tuple[str, str, Any]]]:
    """Qualified name -> [(parameter, kind, default)] of every stubbed function, class
    constructor and method (self and cls left out; `inspect.Parameter.empty` for none)."""
    import math

    def params(args: ast.arguments, drop_first: bool) -> list[tuple[str, str, Any]]:
        out: list[tuple[str, str, Any]] = []
        positional = [*args.posonlyargs, *args.args]
        defaults = [None] * (len(positional) - len(args.defaults)) + list(args.defaults)
        for k, (a, d) in enumerate(zip(positional, defaults, strict=True)):
            kind = "POSITIONAL_ONLY" if k < len(args.posonlyargs) else "POSITIONAL_OR_KEYWORD"
            value = inspect.Parameter.empty if d is None else eval(ast.unparse(d), {"math": math})  # noqa: S307
            out.append((a.arg, kind, value))
        if args.vararg:
            out.append((args.vararg.arg, "VAR_POSITIONAL", inspect.Parameter.empty))
        for a, d in zip(args.kwonlyargs, args.kw_defaults, strict=True):
            value = inspect.Parameter.empty if d is None else eval(ast.unparse(d), {"math": math})  # noqa: S307
            out.append((a.arg, "KEYWORD_ONLY", value))
        if args.kwarg:
            out.append((args.kwarg.arg, "VAR_KEYWORD", inspect.Parameter.empty))
        return out[1:] if drop_first else out

    sigs: dict[str, list[tuple[str, str, Any]]] = {}
    for node in ast.parse(STUB.read_text()).body:
        if isinstance(node, ast.FunctionDef):
            sigs[node.name] = params(node.args, False)
        elif isinstance(node, ast.ClassDef):
            for m in node.body:
                if isinstance(m, ast.FunctionDef) and m.name == "__new__":
                    sigs[node.name] = params(m.args, True)
                elif isinstance(m, ast.FunctionDef) and not m.name.startswith("_") and not m.decorator_list:
                    sigs[f"{node.name}.{m.name}"] = params(m.args, True)
    return sigs


def test_the_runtime_signatures_are_the_stubs_with_real_defaults() -> None:
    """inspect.signature (help(), IDEs at run time) shows the stub's parameters and real
    default values, never `...`: a binding whose default is a Rust constant carries the
    stub's signature as its text_signature (scripts/sync_docstrings.py)."""
    differ = []
    checked = 0
    for name, want in _stub_signatures().items():
        obj: Any = ext
        for part in name.split("."):
            obj = getattr(obj, part, None)
        if obj is None or not callable(obj):
            continue
        try:
            sig = inspect.signature(obj)
        except (TypeError, ValueError):
            continue
        got = [
            (p.name, p.kind.name, p.default)
            for p in sig.parameters.values()
            if p.name not in ("self", "cls") and not p.name.startswith("$")
        ]
        checked += 1
        if got != want or any(d is Ellipsis for _, _, d in got):
            differ.append(f"{name}: runtime {got} vs stub {want}")
    assert checked > 60, checked
    assert not differ, "\n".join(differ)


def test_the_constant_defaults_are_the_values_used() -> None:
    """The literal defaults that the stubs (and so the signatures) show for Rust constants
    are the ones the extension applies."""
    import math

    a = ext.FuzzyPDActuator()
    assert a.params == ext.FuzzyPD().params
    # Unbounded by default (min=-inf, max=inf): a huge command is not clipped.
    big = ext.FuzzyPDActuator(gu=1e6, inc=1e6)
    assert max(abs(big.step(1.0, 0.0)) for _ in range(4)) > 1e3
    clipped = ext.FuzzyPDActuator(gu=1e6, inc=1e6, min=-1.0, max=1.0)
    assert max(abs(clipped.step(1.0, 0.0)) for _ in range(4)) == 1.0
    # zmp_*(min_force=1e-3): 0.9 mN of load is no ZMP, 1.1 mN is one.
    pts = [[0.0, 0.0, 0.0]]
    assert ext.zmp_from_sensors([0.0009], pts) is None
    assert ext.zmp_from_sensors([0.0011], pts) is not None
    # g = 9.81 in the cart-table ZMP: x - z/g * a.
    z = ext.zmp_from_com([0.0, 0.0, 0.981], [1.0, 0.0, 0.0], 1.0)
    assert z[0] == pytest.approx(-0.1)
    sig = inspect.signature(ext.PID)
    assert sig.parameters["output_min"].default == -math.inf


def test_the_api_reference_builds_without_warnings(tmp_path: pathlib.Path) -> None:
    """The user docs and the API reference (mkdocs.yml, mkdocstrings from the docstrings
    and the stubs) build with warnings as errors: a broken cross-reference, a page left
    out of the navigation or a docstring griffe cannot parse fails here."""
    pytest.importorskip("mkdocstrings")
    root = HERE.parent
    result = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-d", str(tmp_path / "site")],
        capture_output=True,
        text=True,
        cwd=root,
        check=False,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    site = tmp_path / "site" / "api"
    page = (site / "walk" / "index.html").read_text()
    # The wrappers of the compiled functions are documented with their parameters.
    assert 'id="dany.walk.walk"' in page and "pattern" in page and "step_length" in page
    balance = (site / "balance" / "index.html").read_text()
    assert 'id="dany.balance.balance_tilt"' in balance and "keep_vertical" in balance
    assert 'id="dany.sim.Simulation.pose_feedforward"' in (site / "sim" / "index.html").read_text()
