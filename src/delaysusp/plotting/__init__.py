"""Figures (matplotlib, Agg backend). The computing core never imports this package."""
