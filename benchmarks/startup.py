"""Start-up time of windcur against bare Python, click and numpy, measured in the same run.

Run by hand from a checkout with windcur installed:  python benchmarks/startup.py [--runs N]
Prints the median wall time of each command over N runs (default 15) and checks the targets:
``windcur --help`` <= 1.5x ``import click``; ``windcur current`` <= 1.2x ``import click, numpy``
+ 20 ms.
"""

import argparse
import statistics
import subprocess
import sys
import time

PY = sys.executable


def median_ms(cmd, runs):
    subprocess.run(cmd, capture_output=True, check=True)  # warm the file cache
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=True)
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=15)
    runs = max(10, ap.parse_args().runs)
    cases = [
        ("python -c pass", [PY, "-c", "pass"]),
        ('python -c "import click"', [PY, "-c", "import click"]),
        ('python -c "import click, numpy"', [PY, "-c", "import click, numpy"]),
        ("windcur --help", [PY, "-m", "windcur", "--help"]),
        ("windcur current --lat 30 --wind 15 --format json",
         [PY, "-m", "windcur", "current", "--lat", "30", "--wind", "15", "--format", "json"]),
    ]
    # An installed package has its bytecode compiled by pip; an editable checkout under
    # PYTHONDONTWRITEBYTECODE would recompile windcur at every start. Compile it once, as pip does.
    import compileall

    import windcur

    compileall.compile_dir(windcur.__path__[0], quiet=1)
    res = {}
    print(f"median of {runs} runs, {PY}")
    for name, cmd in cases:
        res[name] = median_ms(cmd, runs)
        print(f"  {res[name]:8.1f} ms  {name}")
    click_ms = res['python -c "import click"']
    numpy_ms = res['python -c "import click, numpy"']
    help_ms = res["windcur --help"]
    cur_ms = res["windcur current --lat 30 --wind 15 --format json"]
    ok1 = help_ms <= 1.5 * click_ms
    ok2 = cur_ms <= 1.2 * numpy_ms + 20
    print(f"windcur --help / import click          = {help_ms / click_ms:5.2f}  (target <= 1.50) "
          f"{'ok' if ok1 else 'MISSED'}")
    print(f"windcur current vs 1.2 x numpy + 20 ms = {cur_ms:.1f} ms vs {1.2 * numpy_ms + 20:.1f} ms "
          f"{'ok' if ok2 else 'MISSED'}")
    return 0 if ok1 and ok2 else 1


if __name__ == "__main__":
    sys.exit(main())
