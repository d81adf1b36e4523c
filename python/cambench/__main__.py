"""python3 -m cambench ...: the cambench command line in this interpreter, which can run Python
policies (`run --python-policy module:Class`). The cambench binary hands such runs here."""

import signal
import sys

from . import _native, policies


def main():
    # Ctrl-C ends the process as it ends the binary; an interrupted run resumes from its file.
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    _native._install_cli_loader(policies._load_cli_policies)
    return _native._cli_main(["cambench"] + sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
