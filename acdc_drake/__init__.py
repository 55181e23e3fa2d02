"""acdc_drake: language-driven drone cinematography as a Drake systems model."""

__version__ = "0.1.0"
