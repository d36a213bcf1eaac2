"""Wall time of `delaysusp reproduce` (goal: under 60 s on this 2-core machine).

Run: python benchmarks/bench_reproduce.py
Prints the in-process time of one full run and of a fresh process (what a user waits for).
"""

import subprocess
import sys
import tempfile
import time
from pathlib import Path

from delaysusp.cli import main


def run() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        code = main(["reproduce", "--out", str(Path(tmp) / "in_process"), "--quiet"])
        t1 = time.perf_counter()
        proc = subprocess.run(
            [
                sys.executable,
                "-m",
                "delaysusp",
                "reproduce",
                "--out",
                str(Path(tmp) / "proc"),
                "--quiet",
            ],
            capture_output=True,
            text=True,
            check=False,
        )
        t2 = time.perf_counter()
    print(f"reproduce in-process: {t1 - t0:.1f} s (exit {code})")
    print(f"reproduce fresh process: {t2 - t1:.1f} s (exit {proc.returncode})")
    print("goal: < 60 s")


if __name__ == "__main__":
    run()
