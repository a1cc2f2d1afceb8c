"""Simulated people who write recordings in the real device formats (through `sensors`)."""
