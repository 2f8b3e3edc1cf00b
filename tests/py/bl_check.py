"""bl_check.py -- the assertions of the Python tests (tests/py, tests/mpi): check() counts a
result and prints each failure on stderr, so one run shows every discrepancy; finish()
prints "N passed, M failed" and exits non-zero when anything failed."""
import sys

_count = {"passed": 0, "failed": 0}


def check(cond, what):
    if cond:
        _count["passed"] += 1
    else:
        _count["failed"] += 1
        print(f"FAIL: {what}", file=sys.stderr)


def finish_checks():
    print(f"{_count['passed']} passed, {_count['failed']} failed")
    sys.exit(1 if _count["failed"] else 0)
