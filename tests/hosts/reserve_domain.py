#!/usr/bin/env python3
"""Reserves two neighbouring DDS domains for a test script, as cairn::testing::ReserveDomain does
for C++ tests (services/testing/include/cairn/testing/server.h): an abstract-namespace Unix socket
named "cairn-test-dds-domain-D" per domain, held by a process of its own for as long as the script
lives. Nothing on disk.

  reserve_domain.py SCRIPT_PID   prints D (D and D + 1 are reserved) and returns at once

The holder is detached (double fork, new session, standard streams closed), so the script's `$(...)`
and `wait` never wait for it; it exits within half a second of the script.
"""
import os
import random
import socket
import sys
import time


def bind(d):
    s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    try:
        s.bind('\0cairn-test-dds-domain-%d' % d)
        return s
    except OSError:
        s.close()
        return None


def port_free(d):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        s.bind(('127.0.0.1', 7400 + 250 * d + 10))
        return True
    except OSError:
        return False
    finally:
        s.close()


def reserve(seed):
    domains = list(range(100, 225))
    random.Random(seed).shuffle(domains)
    for d in domains:
        # No other reservation within reach: a C++ test may use its domain + 3, a script its + 1.
        probes = [bind(n) for n in range(max(100, d - 3), min(225, d + 4) + 1) if n not in (d, d + 1)]
        near = any(p is None for p in probes)
        for p in probes:
            if p:
                p.close()
        if near:
            continue
        held = [bind(d), bind(d + 1)]
        if all(held) and port_free(d) and port_free(d + 1):
            return d, held
        for h in held:
            if h:
                h.close()
    return None, []


def main():
    script = int(sys.argv[1])
    d, held = reserve(script)
    if d is None:
        print(150)  # none free: the old fixed fallback, as before
        return
    if os.fork() > 0:
        print(d)
        return
    os.setsid()
    if os.fork() > 0:
        os._exit(0)
    devnull = os.open(os.devnull, os.O_RDWR)
    for fd in (0, 1, 2):
        os.dup2(devnull, fd)
    while True:
        try:
            os.kill(script, 0)
        except OSError:
            os._exit(0)
        time.sleep(0.5)


main()
