"""Command-line interface: ``windshear <command>``. Parses, validates, calls the library, prints.

No model logic lives here.
"""
