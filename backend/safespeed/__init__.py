"""safespeed: lumbar-fracture-prevention bridge charts for small high-speed passenger craft."""

__version__ = "0.1.0"
