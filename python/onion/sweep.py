"""A sweep's results (onion sweep: OUT/results.csv and OUT/runs/<name>/)."""
import os

import pandas

from .run import Run


class Sweep:
    """`results`: OUT/results.csv as a pandas DataFrame, one row per run (the varied values,
    status, steps, the masses; docs/outputs.md); `run(name)`: that run's outputs."""

    def __init__(self, folder):
        self.folder = os.fspath(folder)
        table = os.path.join(self.folder, "results.csv")
        if not os.path.exists(table):
            raise FileNotFoundError(f"{table}: no results.csv (is {folder} an onion sweep folder?)")
        self.results = pandas.read_csv(table)

    def run(self, name):
        return Run(os.path.join(self.folder, "runs", str(name)))
