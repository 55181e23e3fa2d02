"""User-facing errors.

Anything a user can fix (a bad scenario file, an unknown scene, a pose inside
an obstacle, an infeasible request) is raised as an `AcdcInputError`.  The
command line turns it into one line on stderr and exit code 2, never a
traceback.  Internal bugs stay ordinary exceptions.
"""


class AcdcInputError(Exception):
    """An input the user can change is invalid; the message says which and how."""

    exit_code = 2


class AcdcSolverError(AcdcInputError):
    """A solver failed on a valid-looking input; the message says what to relax."""

    exit_code = 3
