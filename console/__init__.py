"""The console: the `hri` command line, the Textual app, views and the run directory."""
