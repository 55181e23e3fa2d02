import sys

from acdc_drake.cli import main

sys.exit(main())
