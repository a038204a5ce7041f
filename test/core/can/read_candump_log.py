#!/usr/bin/python3
"""Reads a candump -L log with python-can's CanutilsLogReader (Debian's python3-can) and prints each message
back in compact candump notation, one per line, so the C++ test can compare what we wrote with what the
ecosystem's reader understood. Usage: read_candump_log.py <log file>"""
import sys

import can


def compact(msg):
    if msg.is_error_frame:
        return "ERROR"
    ident = ("%08X" if msg.is_extended_id else "%03X") % msg.arbitration_id
    if msg.is_remote_frame:
        return ident + "#R" + (str(msg.dlc) if msg.dlc else "")
    return ident + "#" + bytes(msg.data).hex().upper()


def main():
    for msg in can.CanutilsLogReader(sys.argv[1]):
        print("%.6f %s %s" % (msg.timestamp, msg.channel, compact(msg)))


if __name__ == "__main__":
    main()
