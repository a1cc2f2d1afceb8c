"""Replay servers: recordings streamed over the devices' own protocols, for tests and demos."""
