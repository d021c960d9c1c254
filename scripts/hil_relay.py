#!/usr/bin/env python3
"""A bad serial line for testing hardware in the loop without hardware.

Opens DEVICE (the target's end, e.g. QEMU's -serial pty /dev/pts/N), makes a new pty and prints
its path on the first line of standard output; then forwards bytes both ways between the two,
dropping or flipping one bit of one byte in every N (counted over both directions, drops and
flips in turn). The HIL link (firmware/include/tvc/fw/hil_link.hpp) must resynchronise on the
next frame and the host resend the request. On SIGTERM or SIGINT it prints what it did (one
line on standard error) and exits 0.

    scripts/hil_relay.py /dev/pts/3 --every 4000
"""
import argparse
import errno
import os
import select
import signal
import sys
import tty


def write_all(fd, data):
    while data:
        try:
            n = os.write(fd, data)
        except BlockingIOError:
            select.select([], [fd], [], 1.0)
            continue
        data = data[n:]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("device", help="the target's end of the line (a pty or serial device)")
    parser.add_argument("--every", type=int, default=4000,
                        help="damage one byte in every N (default 4000)")
    args = parser.parse_args()
    if args.every < 2:
        parser.error("--every must be at least 2")

    target = os.open(args.device, os.O_RDWR | os.O_NOCTTY)
    tty.setraw(target)
    master, slave = os.openpty()
    tty.setraw(slave)  # kept open here: the host's closing it does not hang the master up
    print(os.ttyname(slave), flush=True)

    names = {target: "board->host", master: "host->board"}
    other = {target: master, master: target}
    stats = {name: {"bytes": 0, "dropped": 0, "flipped": 0} for name in names.values()}
    state = {"count": 0, "faults": 0, "stop": False}

    def stop(_signum, _frame):
        state["stop"] = True

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)

    while not state["stop"]:
        try:
            ready, _, _ = select.select([target, master], [], [], 0.5)
        except InterruptedError:
            continue
        for fd in ready:
            try:
                data = os.read(fd, 4096)
            except OSError as e:
                if e.errno in (errno.EIO, errno.EAGAIN):
                    continue
                raise
            s = stats[names[fd]]
            out = bytearray()
            for b in data:
                state["count"] += 1
                s["bytes"] += 1
                if state["count"] % args.every == 0:
                    kind = state["faults"] % 2
                    state["faults"] += 1
                    if kind == 0:
                        s["dropped"] += 1
                        continue
                    b ^= 1 << (state["faults"] % 8)
                    s["flipped"] += 1
                out.append(b)
            write_all(other[fd], bytes(out))

    parts = [f"{name}: {s['bytes']} bytes, {s['dropped']} dropped, {s['flipped']} flipped"
             for name, s in stats.items()]
    print("hil_relay: one byte in every %d damaged; %s" % (args.every, "; ".join(parts)),
          file=sys.stderr, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
