"""Writes the NumPy-style docstrings of the type stubs (python/dany/_dany.pyi, the one
source) into the doc comments of the bindings (crates/dany-py/src/*.rs), so that help(),
IDEs and the stubs say the same thing. tests/test_docs.py checks that they agree.

Where a binding's default is a Rust constant (``ge=D.ge``, ``f64::INFINITY``), pyo3 can only
show ``...`` in the signature; for those the stub's signature, with its literal defaults, is
written as the binding's ``text_signature`` (and tests/test_docs.py checks that the stub's
defaults are the values the runtime uses).

    python scripts/sync_docstrings.py        # rewrite the doc comments
    python scripts/sync_docstrings.py --check  # exit 1 if any would change
"""

from __future__ import annotations

import argparse
import ast
import inspect
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
STUB = ROOT / "python" / "dany" / "_dany.pyi"
SOURCES = sorted((ROOT / "crates" / "dany-py" / "src").glob("*.rs"))


def stub_docs() -> tuple[dict[str, str], dict[str, str], dict[str, dict[str, str]]]:
    """(function docs, class docs, class -> method docs) from the stub."""
    tree = ast.parse(STUB.read_text())
    funcs: dict[str, str] = {}
    classes: dict[str, str] = {}
    methods: dict[str, dict[str, str]] = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and (doc := ast.get_docstring(node)):
            funcs[node.name] = doc
        elif isinstance(node, ast.ClassDef):
            if doc := ast.get_docstring(node):
                classes[node.name] = doc
            methods[node.name] = {
                m.name: d
                for m in node.body
                if isinstance(m, ast.FunctionDef) and (d := ast.get_docstring(m)) and not m.name.startswith("__")
            }
    return funcs, classes, methods


def _text(args: ast.arguments, drop_first: bool, prefix: str = "") -> str:
    """The signature text of `args` without annotations (pyo3's text_signature form)."""
    a = ast.arguments(
        posonlyargs=[ast.arg(x.arg) for x in args.posonlyargs],
        args=[ast.arg(x.arg) for x in args.args],
        vararg=args.vararg and ast.arg(args.vararg.arg),
        kwonlyargs=[ast.arg(x.arg) for x in args.kwonlyargs],
        kw_defaults=list(args.kw_defaults),
        kwarg=args.kwarg and ast.arg(args.kwarg.arg),
        defaults=list(args.defaults),
    )
    if drop_first:
        (a.posonlyargs if a.posonlyargs else a.args).pop(0)
    body = ast.unparse(a)
    return "(" + prefix + (", " if prefix and body else "") + body + ")"


def stub_signatures() -> tuple[dict[str, str], dict[str, str], dict[str, dict[str, str]]]:
    """(function, class constructor, class -> method) signature texts from the stub."""
    tree = ast.parse(STUB.read_text())
    funcs: dict[str, str] = {}
    news: dict[str, str] = {}
    methods: dict[str, dict[str, str]] = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            funcs[node.name] = _text(node.args, drop_first=False)
        elif isinstance(node, ast.ClassDef):
            methods[node.name] = {}
            for m in node.body:
                if not isinstance(m, ast.FunctionDef):
                    continue
                if m.name == "__new__":
                    news[node.name] = _text(m.args, drop_first=True)
                elif not m.name.startswith("__"):
                    methods[node.name][m.name] = _text(m.args, drop_first=True, prefix="$self")
    return funcs, news, methods


# A default that pyo3 cannot print: a constant's path, a macro, a call, a tuple.
CONSTANT_DEFAULT = re.compile(r"=\s*(?:[A-Za-z_]\w*\s*(?:\.|::|!)|\()")


def _names(signature: str) -> list[str]:
    """The parameter names (and a bare ``*``) of a signature text ``(a, b=1, *, c=(0, 1))``
    (Rust's pyo3 attribute or Python's), in order."""
    depth, item, items = 0, "", []
    for ch in signature.strip():
        if ch in "([{":
            depth += 1
            if depth == 1:
                continue
        elif ch in ")]}":
            depth -= 1
            if depth == 0:
                break
        if ch == "," and depth == 1:
            items.append(item)
            item = ""
        elif depth >= 1:
            item += ch
    items.append(item)
    return [i.split("=", 1)[0].strip() for i in items if i.strip()]


def with_text_signature(attrs: list[str], text: str | None) -> list[str]:
    """`attrs` with a `#[pyo3(text_signature = ...)]` of `text` after the signature
    attribute when that has a constant default (and any old one removed)."""
    # An old one, also as rustfmt may have wrapped it: `#[pyo3(`, the text, `)]`.
    drop = set()
    for k, a in enumerate(attrs):
        if "text_signature" in a:
            drop.add(k)
            if not a.lstrip().startswith("#[") and k > 0 and attrs[k - 1].strip() == "#[pyo3(":
                drop.add(k - 1)
            if not a.rstrip().endswith(")]") and k + 1 < len(attrs) and attrs[k + 1].strip() == ")]":
                drop.add(k + 1)
    attrs = [a for k, a in enumerate(attrs) if k not in drop]
    joined = " ".join(attrs)
    start = joined.find("signature = (")
    if text is None or start < 0 or not CONSTANT_DEFAULT.search(joined[start + len("signature = (") :]):
        return attrs
    rust = _names(joined[start + len("signature = ") :])
    stub = [n for n in _names(text) if n not in ("$self", "/")]
    if rust != stub:
        raise SystemExit(f"the stub's signature {stub} is not the binding's {rust}: fix python/dany/_dany.pyi")
    first = next(k for k, a in enumerate(attrs) if "signature = (" in a)
    last = next(k for k in range(first, len(attrs)) if attrs[k].rstrip().endswith(")]"))
    indent = re.match(r"\s*", attrs[first]).group(0)
    escaped = text.replace("\\", "\\\\").replace('"', '\\"')
    line = f'{indent}#[pyo3(text_signature = "{escaped}")]'
    # As rustfmt writes it: on one line if it fits in 100 columns, else wrapped.
    attr = (
        [line] if len(line) <= 100 else [f"{indent}#[pyo3(", f'{indent}    text_signature = "{escaped}"', f"{indent})]"]
    )
    return [*attrs[: last + 1], *attr, *attrs[last + 1 :]]


def doc_lines(doc: str, indent: str) -> list[str]:
    return [f"{indent}///{' ' + line if line else ''}" for line in inspect.cleandoc(doc).splitlines()]


PYCLASS = re.compile(r'#\[pyclass\(name = "(\w+)"')
FN = re.compile(r"^\s*(?:pub(?:\(crate\))? )?fn (\w+)")


def _continues(lines: list[str], i: int) -> bool:
    """Whether line i continues a multi-line attribute (`#[pyo3(signature = (a,` ...)."""
    if i == 0 or FN.match(lines[i]) or re.match(r"\s*(pub )?struct ", lines[i]):
        return False
    if lines[i].strip() == ")]" and lines[i - 1].lstrip().startswith("text_signature = "):
        return True  # the end of a text_signature attribute as rustfmt wraps it
    return lines[i - 1].rstrip().endswith((",", "(")) and not lines[i - 1].lstrip().startswith("///")


def rewrite(
    text: str,
    funcs: dict[str, str],
    classes: dict[str, str],
    methods: dict[str, dict[str, str]],
    signatures: tuple[dict[str, str], dict[str, str], dict[str, dict[str, str]]] = ({}, {}, {}),
) -> str:
    lines = text.splitlines()
    out: list[str] = []
    i = 0
    current_class: str | None = None
    impl_of: dict[str, str] = {}  # Rust struct -> Python class
    # Map Rust struct names to Python class names first.
    for k, line in enumerate(lines):
        m = PYCLASS.search(line)
        if m:
            for nxt in lines[k + 1 : k + 4]:
                s = re.search(r"struct (\w+)", nxt)
                if s:
                    impl_of[s.group(1)] = m.group(1)
                    break
    while i < len(lines):
        line = lines[i]
        impl = re.match(r"^impl (\w+) \{", line)
        if impl:
            current_class = impl_of.get(impl.group(1)) if out and out[-1].strip() == "#[pymethods]" else None
        elif line.startswith("}"):
            current_class = None
        # A block of attributes (and doc comments) before an item.
        if line.lstrip().startswith("#[") or line.lstrip().startswith("///"):
            start = i
            while i < len(lines) and (lines[i].lstrip().startswith(("#[", "///")) or _continues(lines, i)):
                i += 1
            block = lines[start:i]
            item = lines[i] if i < len(lines) else ""
            indent = re.match(r"\s*", block[0]).group(0)
            attrs = [b for b in block if not b.lstrip().startswith("///")]
            joined = " ".join(attrs)
            doc = None
            sig = None
            sig_funcs, sig_news, sig_methods = signatures
            if "#[pyfunction]" in joined and (m := FN.match(item)):
                name = re.search(r'name = "(\w+)"', joined)
                doc = funcs.get(name.group(1) if name else m.group(1))
                sig = sig_funcs.get(name.group(1) if name else m.group(1))
            elif (m := PYCLASS.search(joined)) is not None:
                doc = classes.get(m.group(1))
            elif current_class and FN.match(item) and "#[new]" in joined:
                sig = sig_news.get(current_class)
            elif current_class and (m := FN.match(item)):
                name = re.search(r'name = "(\w+)"', joined) or re.search(r"#\[getter\((\w+)\)\]", joined)
                doc = methods.get(current_class, {}).get(name.group(1) if name else m.group(1))
                sig = sig_methods.get(current_class, {}).get(name.group(1) if name else m.group(1))
            plain = attrs
            attrs = with_text_signature(attrs, sig)
            if doc is not None:
                out.extend(doc_lines(doc, indent))
                out.extend(attrs)
            elif attrs != plain:
                out.extend([b for b in block if b.lstrip().startswith("///")] + attrs)
            else:
                out.extend(block)
            continue
        out.append(line)
        i += 1
    return "\n".join(out) + ("\n" if text.endswith("\n") else "")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--check", action="store_true", help="exit 1 if a doc comment differs from the stub")
    args = p.parse_args()
    funcs, classes, methods = stub_docs()
    signatures = stub_signatures()
    changed = []
    for path in SOURCES:
        text = path.read_text()
        new = rewrite(text, funcs, classes, methods, signatures)
        if new != text:
            changed.append(path)
            if not args.check:
                path.write_text(new)
    for path in changed:
        print(("differs: " if args.check else "rewrote: ") + str(path.relative_to(ROOT)))
    return 1 if args.check and changed else 0


if __name__ == "__main__":
    sys.exit(main())
