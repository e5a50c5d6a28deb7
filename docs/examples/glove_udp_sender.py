#!/usr/bin/env python3
"""Sends glove datagrams to teleop-glove --source udp (docs/glove-udp.md).

Put the few lines of send_sample() into a glove SDK's sample program, where it reads the
glove: one datagram per sample. Run alone, this sends a SIMULATED hand that slowly opens and
closes (20 joint angles, model 1), so the pipeline can be tried without the SDK:

    python3 docs/examples/glove_udp_sender.py --port 9870 --seconds 10
"""
import argparse
import math
import socket
import struct
import time

MODEL_CYBERGLOVE_RAW22 = 0  # 22 raw counts, 1..255
MODEL_JOINT_ANGLES20 = 1    # 20 joint angles, rad
MODEL_CYBERGLOVE_RAW18 = 2  # 18 raw counts, 1..255: a CyberGlove without DIP sensors


def send_sample(sock, address, seq, model, values, stamp_ns=None):
    """One datagram: magic, version 1, model, count, seq, stamp (ns, 0: unknown), values."""
    if stamp_ns is None:
        stamp_ns = time.time_ns()  # when the glove was read, on this machine's clock
    header = struct.pack("<4sBBHQq", b"TGLV", 1, model, len(values), seq, stamp_ns)
    sock.sendto(header + struct.pack("<%dd" % len(values), *values), address)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--host", default="127.0.0.1")
    parser.add_argument("--port", type=int, required=True)
    parser.add_argument("--rate", type=float, default=100.0, help="samples a second")
    parser.add_argument("--seconds", type=float, default=10.0)
    args = parser.parse_args()
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    period = 1.0 / args.rate
    start = time.monotonic()
    seq = 0
    while time.monotonic() - start < args.seconds:
        closure = 0.5 - 0.5 * math.cos(2 * math.pi * (time.monotonic() - start) / 4.0)
        # 4 angles a finger (thumb, index, middle, ring, little): the spread stays 0, the
        # three flexion joints follow the closure.
        angles = [0.0 if k == 0 else 1.2 * closure for f in range(5) for k in range(4)]
        send_sample(sock, (args.host, args.port), seq, MODEL_JOINT_ANGLES20, angles)
        seq += 1
        time.sleep(max(0.0, start + seq * period - time.monotonic()))
    print("sent %d glove datagrams to %s:%d" % (seq, args.host, args.port))


if __name__ == "__main__":
    main()
