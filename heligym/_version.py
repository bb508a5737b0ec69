"""The version, from the installed package metadata (pyproject.toml is its one source)."""

from importlib import metadata

try:
    __version__ = metadata.version("heligym")
except metadata.PackageNotFoundError:  # pragma: no cover - a source tree that is not installed
    __version__ = "0+unknown"
