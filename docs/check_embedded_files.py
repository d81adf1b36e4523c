#!/usr/bin/env python3
"""Checks that every code block a document embeds from a file is that file, byte for byte, so that a
tutorial cannot drift from the code it shows. A block is marked

    <!-- file: path/from/repository/root -->
    ```lang
    ...the file...
    ```

Usage: check_embedded_files.py REPO_ROOT DOC.md... ; --update rewrites the blocks from the files.
"""
import re
import sys
from pathlib import Path

BLOCK = re.compile(r"<!-- file: (?P<path>[^ ]+) -->\n```(?P<lang>[a-z+]*)\n(?P<body>.*?)```\n", re.S)


def main():
    update = "--update" in sys.argv
    args = [a for a in sys.argv[1:] if a != "--update"]
    root = Path(args[0])
    failures = 0
    for doc in args[1:]:
        text = Path(doc).read_text()
        found = 0

        def replace(match):
            nonlocal failures, found
            found += 1
            path = root / match["path"]
            if not path.is_file():
                print(f"{doc}: embedded file {match['path']} does not exist")
                failures += 1
                return match[0]
            content = path.read_text()
            if match["body"] != content:
                if not update:
                    print(f"{doc}: the block of {match['path']} differs from the file "
                          f"(run {sys.argv[0]} {root} {doc} --update)")
                    failures += 1
                return f"<!-- file: {match['path']} -->\n```{match['lang']}\n{content}```\n"
            return match[0]

        new = BLOCK.sub(replace, text)
        if found == 0:
            print(f"{doc}: embeds no file")
            failures += 1
        if update and new != text:
            Path(doc).write_text(new)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
