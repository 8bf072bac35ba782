"""The work budget: one mechanism bounding every long computation.

A *budget* is an optional deadline (seconds of wall time from its start) and a
cancel predicate. Long loops call ``check(stage)`` at their head; when the
deadline has passed or the predicate says stop, ``check`` raises
``BudgetExceeded`` (an ``InputError``: the caller asked for more than it
allowed), naming the stage that was running. Budgets nest: inside
``limited(...)`` blocks the nearest deadline and every cancel predicate apply.

The command line's ``--timeout S`` and the API's ``timeout=`` both open a
``limited(timeout=S)`` block; the GUI's Cancel button is a cancel predicate.
Outside any block ``check`` costs one context-variable read and never raises.

Limits that are known before starting (counts of planes, degrees, output
sizes) are checked up front with ``require_at_most``, so that a refusal comes
before any work rather than after a timeout.
"""
import contextlib
import contextvars
import functools
import math
import time

from freecad_cagd.core.errors import InputError


class BudgetExceeded(InputError):
    """The work went past its deadline, was cancelled, or would exceed a stated limit."""


class _Budget:
    __slots__ = ("deadline", "timeout", "cancelled", "parent")

    def __init__(self, timeout, cancelled, parent):
        self.timeout = timeout
        self.deadline = math.inf if timeout is None else time.monotonic() + timeout
        if parent is not None and parent.deadline < self.deadline:
            self.deadline, self.timeout = parent.deadline, parent.timeout
        self.cancelled = cancelled
        self.parent = parent

    def check(self, stage):
        if time.monotonic() > self.deadline:
            raise BudgetExceeded("time limit of %g s reached%s" % (self.timeout, _during(stage)))
        budget = self
        while budget is not None:
            if budget.cancelled is not None and budget.cancelled():
                raise BudgetExceeded("cancelled%s" % _during(stage))
            budget = budget.parent


def _during(stage):
    return " while %s" % stage if stage else ""


_CURRENT = contextvars.ContextVar("freecad_cagd_budget", default=None)


def validate_timeout(timeout):
    """``timeout`` (seconds, or None for no limit) as a positive float, else ``InputError``."""
    if timeout is None:
        return None
    if isinstance(timeout, bool) or not isinstance(timeout, (int, float)):
        raise InputError("timeout must be a number of seconds, got %r" % (timeout,))
    if not (timeout > 0 and math.isfinite(timeout)):
        raise InputError("timeout must be a positive number of seconds, got %r" % (timeout,))
    return float(timeout)


@contextlib.contextmanager
def limited(timeout=None, cancelled=None):
    """Run the block under a budget of ``timeout`` seconds (None: no deadline) and an
    optional ``cancelled()`` predicate; nested blocks keep the nearer deadline."""
    token = _CURRENT.set(_Budget(validate_timeout(timeout), cancelled, _CURRENT.get()))
    try:
        yield
    finally:
        _CURRENT.reset(token)


def accepts_timeout(func):
    """Give ``func`` a keyword ``timeout=`` (seconds, None for no limit): the call runs inside
    ``limited(timeout)``, the API's form of the command line's ``--timeout``."""
    @functools.wraps(func)
    def bounded(*args, timeout=None, **kwargs):
        with limited(timeout):
            return func(*args, **kwargs)
    return bounded


def check(stage=""):
    """Raise ``BudgetExceeded`` if the current budget is spent or cancelled."""
    budget = _CURRENT.get()
    if budget is not None:
        budget.check(stage)


def remaining():
    """Seconds left before the nearest deadline (``math.inf`` without one)."""
    budget = _CURRENT.get()
    return math.inf if budget is None else budget.deadline - time.monotonic()


def require_at_most(count, limit, what):
    """Refuse up front (``BudgetExceeded``) when ``count`` of ``what`` exceeds ``limit``."""
    if count > limit:
        raise BudgetExceeded("%s: %s is more than the limit of %s" % (what, _fmt(count), _fmt(limit)))


def _fmt(n):
    return "%d" % n if float(n).is_integer() else "%g" % n
