"""The one way windshear opens matplotlib: files only, no screen needed."""

__all__ = ["headless_pyplot"]


def headless_pyplot():
    """matplotlib.pyplot on the non-interactive Agg backend (files only; works with no screen).

    Returns
    -------
    module
        matplotlib.pyplot.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
