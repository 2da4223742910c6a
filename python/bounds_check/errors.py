"""The exceptions of bounds_check (docs/python.md "Errors").

    Error                      every error the module raises on purpose
    +-- UsageError (ValueError)    arguments that cannot be run (the CLI's exit 64)
    +-- InputError (ValueError)    a problem that cannot be used: YAML, expressions, dimensions,
    |                              a CLF that is not positive definite (the CLI's exit 65);
    |                              .file, .line, .column, .message and, for Problem(...), .field
    +-- InternalError (RuntimeError)  a broken invariant or a failed rounding self-test (exit 70)

Ctrl-C during a computation raises KeyboardInterrupt (nothing is certified). The messages are the
CLI's, word for word.
"""


class Error(Exception):
    """Base class of every bounds_check error."""


class UsageError(Error, ValueError):
    """Arguments that cannot be run (unknown method, non-positive radius, wrong dimension)."""


class InputError(Error, ValueError):
    """A problem that cannot be used. str(e) is "FILE:LINE:COL: message" where known.

    Attributes: file, line, column (0 when unknown), message (without the location) and field:
    for problems built from Python values, the argument that holds the defect (e.g.
    "dynamics[1]", "clf"), with line and column counted inside that argument's text.
    """

    def __init__(self, what, file="", line=0, column=0, field=None, message=None):
        super().__init__(what)
        self.file = file
        self.line = line
        self.column = column
        self.field = field
        prefix = file
        if line > 0:
            prefix += f":{line}"
        if column > 0:
            prefix += f":{column}"
        if message is None:
            message = what[len(prefix) + 2:] if prefix and what.startswith(prefix + ": ") else what
        self.message = message


class InternalError(Error, RuntimeError):
    """An internal error of the tool (please report it)."""
