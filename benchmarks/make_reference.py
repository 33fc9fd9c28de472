"""Write the reference workload's patchboard, run tape and coefficient CSV from the spec.

    python benchmarks/make_reference.py

Deterministic (rng 12345 for the tables): running it again gives the same files.
The definitions live in :mod:`hybridsim.bench.workload` (so the installed package can use them).
"""
from pathlib import Path

from hybridsim.bench import write_reference_files

if __name__ == "__main__":
    for path in write_reference_files(Path(__file__).resolve().parent.parent):
        print("wrote", path)
