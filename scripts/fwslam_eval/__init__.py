"""Numeric core of scripts/evaluate_ate.py: trajectory files, association,
Umeyama alignment, ATE/RPE metrics and plots.

Every problem with the user's input raises EvalError with one line naming the
file (and the line and column where one applies); the script prints it and
exits with status 2.
"""


class EvalError(Exception):
    """Bad input: the message is one line that names the file at fault."""
