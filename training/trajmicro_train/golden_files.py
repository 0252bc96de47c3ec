"""Writing a golden file, or checking that the committed one is what the code computes now (the
`--check` of every golden generator, which pytest runs)."""
from __future__ import annotations

import argparse
import os
from typing import Callable, List, Optional


def write_or_check(path: str, text: str, check: bool) -> int:
    """Writes text to path, or (check) compares it with the file there and prints the verdict;
    1 for a difference."""
    path = os.path.normpath(path)
    if check:
        same = os.path.exists(path) and open(path).read() == text
        print(f"{'same' if same else 'DIFFERENT'}  {path}")
        return 0 if same else 1
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)
    print(f"wrote {path}")
    return 0


def single_file_main(description: str, path: str, make_text: Callable[[], str],
                     argv: Optional[List[str]] = None) -> int:
    """The command line of a generator that writes one golden file: [--check]."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args(argv)
    return write_or_check(path, make_text(), args.check)
