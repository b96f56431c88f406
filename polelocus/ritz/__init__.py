"""Ritz-Galerkin model of the line in the sine basis (E6, E7) or the enriched basis
(docs/theory.rst, "Enriched basis"), and its state-space poles (E8)."""
