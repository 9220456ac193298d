"""Objects that break the docstring rules on purpose, so test_docstrings can show it fails."""


def forgets_a_parameter(first_m, second_s):
    """Add nothing.

    Parameters
    ----------
    first_m : float
        A length, m.
    """
    return first_m, second_s
