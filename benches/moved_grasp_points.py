"""Issue 12's moved grasp points on paper_capture, every point with seeds 0-2 (9 plans): status
and the result checks of tests/test_capture_untuned.py, whose `make test` run plans seed 0 only.

Usage: .venv/bin/python benches/moved_grasp_points.py
Exit 1 when a plan is not exact or fails a check.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from test_capture_untuned import check_moved_point  # noqa: E402

POINTS = ((1.5, 0.5), (1.6, 0.0), (1.2, 0.6))


def main() -> int:
    bad = 0
    for point in POINTS:
        for seed in (0, 1, 2):
            t0 = time.process_time()
            failed = check_moved_point(point, seed)
            bad += bool(failed)
            print(f"{point} seed {seed}: {'exact, checks pass' if not failed else failed} "
                  f"({time.process_time() - t0:.2f} s CPU)", flush=True)
    print(f"{9 - bad}/9 exact and passing the checks")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
