#!/usr/bin/env python3
"""Runs client/python/motionq_example.py against a real motionq-server on a loopback port.

Usage: python_example_test.py SERVER_BINARY EXAMPLE_SCRIPT STUB_DIR TEST_DATA_DIR
"""
import os
import re
import subprocess
import sys
import tempfile
import time


def start_server(binary, db_path):
    server = subprocess.Popen([binary, "--listen", "127.0.0.1:0", "--db", db_path],
                              stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    log = ""
    while time.monotonic() < deadline:
        line = server.stderr.readline()
        if not line:
            break
        log += line
        match = re.search(r"listening on (127\.0\.0\.1:\d+)", line)
        if match:
            return server, match.group(1)
    server.kill()
    sys.exit(f"motionq-server did not report its address:\n{log}")


def run_example(script, stub_dir, server, asf, amc, label):
    env = dict(os.environ, PYTHONPATH=stub_dir)
    return subprocess.run([sys.executable, script, "--server", server, "--asf", asf, "--amc", amc,
                           "--label", label, "-k", "3"],
                          env=env, capture_output=True, text=True, timeout=60)


def check(condition, message, result):
    if not condition:
        sys.exit(f"FAIL: {message}\nstdout:\n{result.stdout}\nstderr:\n{result.stderr}")


def main():
    binary, script, stub_dir, data = sys.argv[1:5]
    with tempfile.TemporaryDirectory() as tmp:
        server, address = start_server(binary, os.path.join(tmp, "motionq.db"))
        try:
            run = run_example(script, stub_dir, address, f"{data}/09.asf", f"{data}/09_01.amc",
                              "run")
            check(run.returncode == 0, "first upload failed", run)
            check(re.search(r"^uploaded clip 1 \(new\): 148 frames, symbols \w+\(\d+\)",
                            run.stdout, re.M), "upload line", run)

            walk = run_example(script, stub_dir, address, f"{data}/07.asf",
                               f"{data}/07_01.amc", "walk")
            check(walk.returncode == 0, "second upload failed", walk)
            check("uploaded clip 2 (new): 316 frames" in walk.stdout, "upload line", walk)
            hits = re.findall(r"^\s+(\d+)\s+(\d+)\s+(\S+)\s+(\S+)\s+([0-9.]+)$", walk.stdout, re.M)
            check(hits == [("1", "1", "09_01.amc", "run", hits[0][4] if hits else "")],
                  "one hit, the run clip", walk)

            bad = run_example(script, stub_dir, address, f"{data}/07.asf", f"{data}/07.asf", "")
            check(bad.returncode == 13 and "INVALID_ARGUMENT" in bad.stderr,
                  "an ASF sent as AMC is INVALID_ARGUMENT (exit 13)", bad)
        finally:
            server.terminate()
            server.wait(timeout=20)
    print("python example: OK")


if __name__ == "__main__":
    main()
