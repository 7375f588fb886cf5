"""Python client of a stitchlab coordinator: sweeps, jobs, results and datasets as pandas
DataFrames and NumPy arrays. See docs/python.md."""

from stitchlab.client import Client, StitchlabError

__all__ = ["Client", "StitchlabError"]
