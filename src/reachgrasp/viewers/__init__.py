"""Offline figures (matplotlib, Agg backend, PNG files)."""
