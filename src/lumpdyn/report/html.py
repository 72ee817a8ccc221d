"""Assembly of the self-contained HTML report: sections, tables, figures, plotly.js inlined once.

A report is a list of :class:`Section` objects, each holding HTML blocks (tables, notes) and
figures.  Figures are plain JSON-able dicts:

* ``{"kind": "plot", "data": [...], "layout": {...}}``: a plotly figure as plotly.js takes it;
* ``{"kind": "modes", ...}``: an animated wireframe viewer (see :mod:`lumpdyn.report.modeview`).

Every figure's data goes into one ``<script type="application/json">`` block and is drawn by a
small script after the page loads; ``window.lumpdynRendered`` turns true (and
``window.lumpdynRenderMs`` holds ``performance.now()``) once every figure has been drawn, which
the browser tests and the benchmark wait for.  Nothing is fetched from the network.
"""

from __future__ import annotations

import html as _html
import json
from dataclasses import dataclass, field
from importlib import resources

import numpy as np

from lumpdyn._numbers import number_text


@dataclass
class Section:
    """One section of the report: a title, HTML blocks and figures, in order."""

    title: str
    anchor: str
    blocks: list = field(default_factory=list)  #: ("html", text) or ("figure", dict)

    def html(self, text: str) -> None:
        self.blocks.append(("html", text))

    def note(self, text: str) -> None:
        self.blocks.append(("html", f"<p class='note'>{esc(text)}</p>"))

    def figure(self, fig: dict, caption: str = "") -> None:
        self.blocks.append(("figure", {**fig, "caption": caption}))

    def table(self, header, rows, caption: str = "") -> None:
        self.blocks.append(("html", table(header, rows, caption)))


def esc(text) -> str:
    """HTML-escaped ``str(text)``."""
    return _html.escape(str(text), quote=True)


class Num(str):
    """A number already written as text (:func:`lumpdyn._numbers.frequency_texts`): a numeric cell."""


def fmt(v, digits: int = 4) -> str:
    """A table cell: numbers with ``digits`` significant digits in plain notation from 1e-3 to 1e7
    (:func:`lumpdyn._numbers.number_text`: ``18280``, not ``1.828e+04``), None as an empty cell."""
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return "" if not np.isfinite(v) else number_text(v, digits)
    return str(v)


def table(header, rows, caption: str = "") -> str:
    """An HTML table; cells are formatted with :func:`fmt` and escaped (``("raw", html)`` is not)."""
    def cell(v, tag):
        if isinstance(v, tuple) and len(v) == 2 and v[0] == "raw":
            return f"<{tag}>{v[1]}</{tag}>"
        num = isinstance(v, (int, float, np.integer, np.floating, Num)) and not isinstance(v, (bool, np.bool_))
        return f"<{tag}{' class=num' if num else ''}>{esc(fmt(v))}</{tag}>"

    cap = f"<caption>{esc(caption)}</caption>" if caption else ""
    head = "".join(cell(h, "th") for h in header)
    body = "".join("<tr>" + "".join(cell(v, "td") for v in r) + "</tr>" for r in rows)
    return f"<table>{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _json_default(obj):
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def _clean(obj):
    """NaN and infinities become None (JSON null) so the JSON stays valid."""
    if isinstance(obj, float):
        return obj if np.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    return obj


def _script_json(obj) -> str:
    """JSON safe inside ``<script>``: ``<``, ``>`` and ``&`` escaped as unicode."""
    text = json.dumps(_clean(obj), default=_json_default, separators=(",", ":"), allow_nan=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def plotly_js() -> str:
    """The plotly.js bundle shipped with the plotly package (inlined once per report)."""
    from plotly.offline import get_plotlyjs

    return get_plotlyjs()


def _asset(name: str) -> str:
    return (resources.files("lumpdyn.report") / name).read_text(encoding="utf-8")


def assemble(title: str, sections: list, subtitle: str = "") -> str:
    """The whole report as one HTML document.

    Parameters
    ----------
    title : str
        Page title and heading.
    sections : list of Section
    subtitle : str
        One line under the heading (what the report was made from).

    Returns
    -------
    str
        The HTML text: plotly.js inlined once, figure data as one JSON block, no external link.
    """
    figures, parts, toc = [], [], []
    for s in sections:
        toc.append(f"<li><a href='#{esc(s.anchor)}'>{esc(s.title)}</a></li>")
        body = []
        for kind, item in s.blocks:
            if kind == "html":
                body.append(item)
                continue
            fid = f"fig{len(figures)}"
            figures.append({"id": fid, **item})
            cap = f"<figcaption>{esc(item['caption'])}</figcaption>" if item.get("caption") else ""
            cls = "figure modes" if item["kind"] == "modes" else "figure"
            body.append(f"<figure class='{cls}' id='{fid}' data-kind='{esc(item['kind'])}'></figure>{cap}")
        parts.append(f"<section id='{esc(s.anchor)}'><h2>{esc(s.title)}</h2>{''.join(body)}</section>")
    return (
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
        f"<meta name='viewport' content='width=device-width, initial-scale=1'><title>{esc(title)}</title>"
        f"<style>{_asset('report.css')}</style></head><body>"
        f"<header><h1>{esc(title)}</h1><p class='sub'>{esc(subtitle)}</p>"
        f"<nav><ul>{''.join(toc)}</ul></nav></header><main>{''.join(parts)}</main>"
        f"<script type='application/json' id='lumpdyn-figures'>{_script_json(figures)}</script>"
        # plotly.js last: the tables show while the browser compiles it
        f"<script>{plotly_js()}</script><script>{_asset('report.js')}</script></body></html>"
    )


__all__ = ["Section", "assemble", "esc", "fmt", "plotly_js", "table"]
