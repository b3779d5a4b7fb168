"""PASS/FAIL lines for the cli test scripts' embedded Python: check(...) each quantity, then finish()."""

_ok = True


def check(cond, text):
    """Prints PASS or FAIL with the text; a FAIL makes finish() exit 1."""
    global _ok
    _ok = _ok and bool(cond)
    print(("PASS" if cond else "FAIL") + "  " + text)


def finish():
    raise SystemExit(0 if _ok else 1)
