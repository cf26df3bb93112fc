"""hexafz: design, check, compile and fly fuzzy-logic controllers for multirotors."""

__version__ = "0.1.0"
