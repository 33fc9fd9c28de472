"""Run the benchmark harness: ``python benchmarks/run.py [--quick] [--out DIR]``
(the same as ``hybridsim bench``).  Writes benchmarks/results.json and benchmarks/RESULTS.md."""
import sys

from hybridsim.cli import main

sys.exit(main(["bench", *sys.argv[1:]]))
