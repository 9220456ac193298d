"""``python -m windshear``: the same as the ``windshear`` command."""

import sys

from windshear.cli.main import main

sys.exit(main())
