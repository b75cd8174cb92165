"""Scenarios: the TOML schema, desired trajectories, and the builders that turn a scenario into run objects."""
