import sys

from ligafab.cosim.cli import main

sys.exit(main())
