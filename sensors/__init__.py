"""Readers and writers of real device formats, and live stream clients (left edge)."""
