"""One module per group of `hri` subcommands; each defines `register(sub)`."""
