"""Widgets of the console: frames, plots, tables and the generated config form."""
