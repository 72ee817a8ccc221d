"""Figures (matplotlib PNG, plotly) and the self-contained HTML report."""
