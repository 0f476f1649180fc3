"""What the Foxglove test scripts share: failures collected by check(), and main's frame: the case
named by the first argument, run in a fresh temporary folder that is removed afterwards, then a
summary line and the exit status (0 pass, 1 fail, 2 unknown case, 77 skipped)."""
import shutil
import sys
import tempfile

SKIP = 77
FAILURES = []
_print_limit = [None]  # print at most this many FAIL lines (None: all); every failure counts


def check(condition, what):
    if not condition:
        FAILURES.append(what)
        if _print_limit[0] is None or len(FAILURES) <= _print_limit[0]:
            print("FAIL: " + what)
    return condition


def run_case(cases, prefix, print_limit=None):
    """Runs cases[sys.argv[1]](out_dir) in a new folder named PREFIX_CASE_*. A case that returns
    SKIP is skipped (no summary); otherwise it passes when no check() failed."""
    _print_limit[0] = print_limit
    case = sys.argv[1]
    out_dir = tempfile.mkdtemp(prefix=f"{prefix}_{case}_")
    try:
        if case not in cases:
            print("unknown case " + case)
            return 2
        if cases[case](out_dir) == SKIP:
            return SKIP
    finally:
        shutil.rmtree(out_dir, ignore_errors=True)
    print(f"{case}: {'FAILED, ' + str(len(FAILURES)) + ' problems' if FAILURES else 'passed'}")
    return 1 if FAILURES else 0
