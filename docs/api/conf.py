"""Sphinx configuration of windshear's API reference (``make docs`` builds it into build/docs)."""

import windshear

project = "windshear"
author = "the windshear developers"
copyright = "the windshear developers, BSD-3-Clause"
release = windshear.__version__
version = release

extensions = ["sphinx.ext.autodoc", "sphinx.ext.viewcode", "numpydoc"]

# the narrative documentation is the Markdown beside this folder (docs/*.md); this is the API
exclude_patterns = ["_build"]
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "show-inheritance": True}
# numpydoc renders each docstring's sections; its own member tables would list every method
# twice next to autodoc's
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
html_theme = "alabaster"
html_static_path = []
