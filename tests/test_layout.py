"""The Python layout: the library (python/src/mrbd) never imports the study built on it
(validation/src/mrbd_validation), and no test module imports another test module (what they
share is in tests/support/ or conftest.py). Read with ast, nothing is imported."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LIBRARY = ROOT / "python" / "src" / "mrbd"
STUDY = "mrbd_validation"
TESTS = ROOT / "tests"


def imported_modules(path):
    """Every module name an import statement of the file names, at any depth (lazy imports in
    functions included); a relative import as written (leading dots)."""
    names = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
        if isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            module = "." * node.level + (node.module or "")
            names.append(module)
            # `from . import x` / `from mrbd import x` may name a module too
            names += [
                f"{module}.{alias.name}" if node.module else module + alias.name for alias in node.names
            ]
    return names


def study_imports(path):
    return [m for m in imported_modules(path) if m == STUDY or m.startswith(STUDY + ".")]


def test_imported_modules_sees_lazy_and_from_imports(tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text("import os\ndef f():\n    from mrbd_validation.paper import data\n")
    assert study_imports(probe) == ["mrbd_validation.paper", "mrbd_validation.paper.data"]


def test_the_library_does_not_import_the_study():
    modules = sorted(LIBRARY.rglob("*.py"))
    assert len(modules) > 10, modules  # the scan sees the library
    found = {str(p.relative_to(ROOT)): study_imports(p) for p in modules}
    assert {p: m for p, m in found.items() if m} == {}


def test_the_study_package_is_not_inside_the_library():
    assert not (LIBRARY / "paper").exists() and not (LIBRARY / "bench").exists()
    assert (ROOT / "validation" / "src" / STUDY / "__init__.py").is_file()


def test_no_test_module_imports_another_test_module():
    test_modules = {p.stem for p in TESTS.glob("test_*.py")}
    assert len(test_modules) > 20, test_modules
    found = {}
    for path in sorted(TESTS.rglob("*.py")):
        hits = [m for m in imported_modules(path) if m.split(".")[0].lstrip(".") in test_modules]
        if hits:
            found[str(path.relative_to(ROOT))] = hits
    assert found == {}
