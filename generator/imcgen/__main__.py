import sys

from imcgen.cli import main

sys.exit(main())
