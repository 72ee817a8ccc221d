"""docs/updating.md's generated block is what `python -m lumpdyn.updating.hypotheses` prints now."""

from pathlib import Path

from lumpdyn.updating.hypotheses import DOCS_BEGIN, DOCS_END, document

DOCS = Path(__file__).resolve().parents[2] / "docs" / "updating.md"


def test_docs_block_is_regenerated_unchanged():
    text = DOCS.read_text(encoding="utf-8")
    assert text.count(DOCS_BEGIN) == 1 and text.count(DOCS_END) == 1
    block = text.split(DOCS_BEGIN, 1)[1].split(DOCS_END, 1)[0].strip("\n")
    fresh = document()
    if block != fresh:  # name the first line that differs
        old, new = block.splitlines(), fresh.splitlines()
        k = next((i for i, (a, b) in enumerate(zip(old, new)) if a != b), min(len(old), len(new)))
        raise AssertionError(f"docs/updating.md line {k + 1} of the generated block differs from a fresh run:\n"
                             f"  docs:  {old[k] if k < len(old) else '(none)'}\n"
                             f"  fresh: {new[k] if k < len(new) else '(none)'}\n"
                             "regenerate it with: PYTHONPATH=src python -m lumpdyn.updating.hypotheses")
