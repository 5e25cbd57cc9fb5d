"""Ground motions: records, readers, response spectra and design spectra."""

from .record import Record

__all__ = ["Record"]
