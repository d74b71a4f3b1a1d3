"""Start-up cost: ``windcur --help`` must not import the heavy modules (issue: performance)."""

import subprocess
import sys

HEAVY = ("numpy", "pyproj", "rich")


def _imported(args):
    """Top-level modules imported by ``python -X importtime -m windcur ARGS``."""
    proc = subprocess.run([sys.executable, "-X", "importtime", "-m", "windcur", *args],
                          capture_output=True, text=True, check=True)
    names = set()
    for line in proc.stderr.splitlines():
        if line.startswith("import time:") and "|" in line:
            name = line.rsplit("|", 1)[1].strip()
            names.add(name.split(".")[0])
    return names, proc.stdout


def test_help_imports_no_heavy_module():
    names, out = _imported(["--help"])
    assert "windcur" in names and "click" in names  # the measurement works
    assert "Usage:" in out
    assert not names & set(HEAVY), sorted(names & set(HEAVY))


def test_subcommand_help_imports_no_heavy_module():
    for cmd in ("current", "table", "route", "eta-error"):
        names, _ = _imported([cmd, "--help"])
        assert not names & set(HEAVY), (cmd, sorted(names & set(HEAVY)))


def test_current_does_not_import_pyproj():
    names, _ = _imported(["current", "--lat", "30", "--wind", "15", "--format", "json"])
    assert "numpy" in names
    assert "pyproj" not in names and "rich" not in names
