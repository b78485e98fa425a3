"""What the peers' scripts share: single-threaded BLAS, the Hopf point from the
command line, timeit medians, one JSON line per task."""

import os

# One thread, as follower's benches (faer Par::Seq): set before NumPy loads BLAS.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import json  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import timeit  # noqa: E402


def hopf_point():
    """(sigma0, omega0) as the runner passes them: the values of
    `follower critical --method shoot --json`, never typed in."""
    if len(sys.argv) != 3:
        sys.exit(f"usage: {sys.argv[0]} SIGMA0 OMEGA0 (benches/peers/run passes shooting's Hopf point)")
    return float(sys.argv[1]), float(sys.argv[2])


def median_seconds(fn, repeat=7):
    """timeit's recommended practice: autorange picks a loop count that takes
    >= 0.2 s, then `repeat` such loops; the median seconds per call (the minimum
    is printed too, as the least disturbed run on a shared machine)."""
    timer = timeit.Timer(fn)
    number, _ = timer.autorange()
    runs = [t / number for t in timer.repeat(repeat=repeat, number=number)]
    return statistics.median(runs), min(runs)


def emit(task, fn, error, **extra):
    """Times `fn` and prints one JSON line: task, median and min seconds, error."""
    median, best = median_seconds(fn)
    print(json.dumps({"task": task, "median_s": median, "min_s": best, "error": error, **extra}), flush=True)
