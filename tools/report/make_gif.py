#!/usr/bin/env python3
"""Assemble PNG frames into an animated GIF (Pillow): make_gif.py OUT.gif FRAME.png ...

Used by `prtlab demo light-rotation`; 250 ms per frame, looping forever.
"""
import sys

from PIL import Image


def main(argv):
    if len(argv) < 3:
        print("usage: make_gif.py OUT.gif FRAME.png ...", file=sys.stderr)
        return 2
    frames = [Image.open(p).convert("RGB") for p in argv[2:]]
    frames[0].save(argv[1], save_all=True, append_images=frames[1:], duration=250, loop=0)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
