"""Safe expressions over problem variables (see :mod:`hybridsim.expressions`).

The parser lives one layer down, beside the errors, so that the analog console's
``function`` sources compile the same whitelisted expressions; the tape layer
re-exports it under its old name.
"""
from ..expressions import (FUNCTIONS, SITES, SMOOTH, TIME_FUNCTIONS, Context, Expr, breaks,  # noqa: F401
                           exits, fmt, is_number, linear_coefficients, parse,
                           time_function)
