"""Issue 18's layout target: no package of lumpdyn has more than 15 modules (its __init__ aside)."""

from pathlib import Path

import lumpdyn

MAX_MODULES = 15


def test_no_package_has_more_than_15_modules():
    root = Path(lumpdyn.__file__).parent
    sizes = {str(init.parent.relative_to(root.parent)): sum(1 for p in init.parent.glob("*.py") if p.name != "__init__.py")
             for init in root.rglob("__init__.py")}  # fmt: skip
    assert len(sizes) > 5  # the walk found the sub-packages
    over = {pkg: n for pkg, n in sizes.items() if n > MAX_MODULES}
    assert not over, f"packages over {MAX_MODULES} modules: {over}"
