"""Robot logs: read/write (io), the monitor over a log (replay), semi-synthetic contacts (inject),
identification of the base parameters from a log (identify), and the `replay` / `identify` subcommands (commands)."""
