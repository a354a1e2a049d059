"""The check helper of the Python test scripts beside this file: prints ok/FAIL per
assertion and keeps the failures, so a script reports every failure, not the first."""

FAILS = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        FAILS.append(what)
    return cond
