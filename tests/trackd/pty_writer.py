#!/usr/bin/env python3
"""Feeds one source of a capture into a pseudo-terminal, as a sniffer on a USB port would.

    pty_writer.py CAPTURE SOURCE NAMEFILE GOFILE SPEED DONEFILE

Writes the slave's path into NAMEFILE, waits for GOFILE to exist (trackd has been started),
then writes the source's bytes paced by the capture's times divided by SPEED, and closes
the master side: an unplug, as far as the reader can tell (its /dev/pts node goes away).
It keeps its own slave descriptor open until DONEFILE exists, so the kernel cannot hand
the pty's number to another process meanwhile (trackd's retries would open that one)."""
import os
import pty
import sys
import time
import tty


def main():
    cap, source, namefile, gofile, speed, donefile = sys.argv[1:7]
    speed = float(speed)
    chunks = []
    with open(cap) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            t, src, payload = line.rstrip("\n").split(" ", 2)
            if src == source and not payload.startswith("!"):
                chunks.append((float(t), bytes.fromhex(payload)))
    master, slave = pty.openpty()
    # Raw from the start: bytes written before trackd configures the port must not be
    # rewritten by the line discipline (CR -> NL, echo).
    tty.setraw(slave)
    with open(namefile + ".tmp", "w") as f:
        f.write(os.ttyname(slave) + "\n")
    os.rename(namefile + ".tmp", namefile)
    deadline = time.monotonic() + 20
    while not os.path.exists(gofile):
        if time.monotonic() > deadline:
            sys.exit("pty_writer: trackd never started")
        time.sleep(0.05)
    start = time.monotonic()
    t0 = chunks[0][0] if chunks else 0.0
    for t, data in chunks:
        delay = start + (t - t0) / speed - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        os.write(master, data)
    time.sleep(0.5)
    os.close(master)
    deadline = time.monotonic() + 30
    while not os.path.exists(donefile) and time.monotonic() < deadline:
        time.sleep(0.05)
    os.close(slave)


if __name__ == "__main__":
    main()
