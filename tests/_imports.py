"""What a source file imports, read with ast (nothing is imported): the one collector of
``test_layers.py`` (DESIGN.md's layer rules) and ``test_names.py`` (import cycles)."""

import ast
from pathlib import Path

#: the package's source folder
SRC = Path(__file__).resolve().parents[1] / "src" / "lumpdyn"


def imports(path: Path, top_level_only: bool = False):
    """``(name, line)`` of every import in ``path``.

    ``import a.b`` gives ``a.b``; ``from a import b`` gives ``a`` and ``a.b`` (``b`` may be a module
    or a name defined in ``a``).  Relative imports are skipped (the package uses none).  With
    ``top_level_only``, only the module's own statements count (an import inside a function is not
    a cycle at load time).
    """
    tree = ast.parse(Path(path).read_text(encoding="utf-8"))
    for node in tree.body if top_level_only else ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name, node.lineno
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module, node.lineno
            for a in node.names:
                yield f"{node.module}.{a.name}", node.lineno
