"""rotor_exudyn: helicopter rotor structural loads from measured airloads."""
import os

# The FEM's matrices are small (N < 300): a multithreaded BLAS only adds synchronisation (35 % on a
# full-FEM revolution on 2 cores, bench/bench_fem_flight.py) and oversubscribes the cores of a
# sweep's worker processes. This takes effect when rotor_exudyn is imported before numpy (the CLI,
# the benches, the validation scripts); a user's own setting wins.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
