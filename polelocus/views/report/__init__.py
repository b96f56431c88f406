"""HTML and PDF design reports (Jinja2 templates, WeasyPrint): :func:`render_report`."""

from polelocus.views.report.render import render_report

__all__ = ["render_report"]
