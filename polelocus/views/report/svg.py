"""matplotlib figures as inline SVG elements for the report.

Every figure of a report is written into the same HTML document, so the ids inside each
SVG (glyph paths, clip paths, images) are prefixed with the figure's own key: without it
two figures defining ``clip-path="url(#p0123abcd)"`` differently would clip each other.
The SVG is made reproducible (no date in its metadata, a fixed hash salt for matplotlib's
ids) so the same inputs give the same report. Text stays text (``svg.fonttype = "none"``):
matplotlib names DejaVu Sans first and a chain of common sans-serif fonts after it, so a
reader without DejaVu Sans sees a narrower sans-serif in the same places; the text can be
searched and copied in the HTML and the PDF, and WeasyPrint draws the figures about three
times faster than with every glyph as a path.
"""

import io
import re

__all__ = ["figure_svg", "MAX_WIDTH"]

_ID = re.compile(r'\bid="([^"]+)"')
_HREF = re.compile(r'((?:xlink:)?href)="#([^"]+)"')
_URL = re.compile(r"url\(#([^)]+)\)")
_HEAD = re.compile(r"^.*?(?=<svg\b)", re.S)


#: Widest figure drawn at its own size, inches. The report's text is about 6.7 in wide
#: (A4 less the margins), so a wider figure is scaled down on the page and its text with it;
#: a figure wider than this is first redrawn at this width (its layout engine re-placing the
#: panels), so its labels stay readable, at least 6.7 / 8.5 of their size.
MAX_WIDTH = 8.5


def figure_svg(fig, key, max_width=MAX_WIDTH):
    """The SVG element of ``fig`` (closed afterwards), ids prefixed with ``key``.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    key : str
        Unique in the document (letters, digits, ``-``).
    max_width : float
        A wider figure (inches) is resized to this width, its height in proportion,
        before it is written (see :data:`MAX_WIDTH`).

    Returns
    -------
    markupsafe.Markup
        ``<svg ...>...</svg>`` without the XML declaration and doctype, with
        ``role="img"``; its ``width``/``height`` (pt) give the natural size and the
        ``viewBox`` lets the stylesheet scale it.
    """
    import matplotlib
    import matplotlib.pyplot as plt
    from markupsafe import Markup

    w, h = fig.get_size_inches()
    if w > max_width:
        fig.set_size_inches(max_width, h * max_width / w)
    buf = io.StringIO()
    try:
        with matplotlib.rc_context({"svg.hashsalt": f"polelocus-{key}",
                                    "svg.fonttype": "none"}):
            fig.savefig(buf, format="svg", metadata={"Date": None})
    finally:
        plt.close(fig)
    text = _HEAD.sub("", buf.getvalue(), count=1)
    text = _ID.sub(lambda m: f'id="{key}-{m.group(1)}"', text)
    text = _HREF.sub(lambda m: f'{m.group(1)}="#{key}-{m.group(2)}"', text)
    text = _URL.sub(lambda m: f"url(#{key}-{m.group(1)})", text)
    text = text.replace("<svg ", '<svg role="img" ', 1)
    return Markup(text.strip())
