"""The folders are layers: a module imports only its own folder and the folders below it."""

import ast
from pathlib import Path

import pytest

import raster_edu

PACKAGE = Path(raster_edu.__file__).resolve().parent
# Lowest first. Folders on one rank may not import each other.
RANKS = [
    {"core"},
    {"scene"},
    {"raster"},
    {"shade"},
    {"raytrace"},
    {"gi"},
    {"render"},
    {"teaching", "checks"},
    {"cli"},
]
RANK = {name: i for i, names in enumerate(RANKS) for name in names}


def _layer(module: str) -> str:
    """``raster_edu.shade.lighting`` -> ``shade``; ``raster_edu.render`` -> ``render``."""
    return module.split(".")[1] if module.count(".") else ""


def _imports(path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("raster_edu"):
            if node.module == "raster_edu":
                yield from (f"raster_edu.{alias.name}" for alias in node.names)
            else:
                yield node.module
        elif isinstance(node, ast.Import):
            yield from (a.name for a in node.names if a.name.startswith("raster_edu."))


SOURCES = sorted(p for p in PACKAGE.rglob("*.py") if p.name != "__init__.py" or p.parent != PACKAGE)


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_imports_a_layer_above_its_own(path):
    relative = path.relative_to(PACKAGE)
    own = relative.parts[0] if len(relative.parts) > 1 else relative.stem
    assert own in RANK, f"{relative}: folder {own!r} has no place in tests/test_layout.py's RANKS"
    for module in _imports(path):
        target = _layer(module)
        if target == own:
            continue
        assert target in RANK, f"{relative} imports {module}, which is in no layer"
        assert RANK[target] < RANK[own], f"{relative} ({own}) imports {module} ({target}), not below it"


def test_every_layer_folder_is_a_package():
    for names in RANKS:
        for name in names:
            folder = PACKAGE / name
            if folder.is_dir():
                assert (folder / "__init__.py").is_file(), name
