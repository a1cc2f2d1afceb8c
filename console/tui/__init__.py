"""The Textual console (`hri tui`); see docs/tui.md. Importing this package imports nothing."""
