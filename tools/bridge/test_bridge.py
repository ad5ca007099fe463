#!/usr/bin/env python3
"""The bridge's own logic, without a camera or MediaPipe (make test-bridge
runs it first): the identity kept across re-detection, and only the
bridge's lines on stderr. Ends with "bridge tests: N passed, N failed"."""
import importlib.machinery
import importlib.util
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "sodnf-bridge-mediapipe")
loader = importlib.machinery.SourceFileLoader("bridge", SCRIPT)
spec = importlib.util.spec_from_loader("bridge", loader)
bridge = importlib.util.module_from_spec(spec)
loader.exec_module(bridge)

passed = failed = 0


def check(what, ok):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print("bridge tests: FAILED: %s" % what)


# found, lost, found again near within the timeout: the same person
ident = bridge.Identity(2.0, 0.15)
check("the first person is body 1", ident.seen(0.0, (0.50, 0.40)) == 1)
check("followed: still body 1", ident.seen(0.1, (0.52, 0.41)) == 1)
ident.lost()
check("found again near, 1 s later: body 1", ident.seen(1.1, (0.55, 0.42)) == 1 and ident.reids == 1)
ident.lost()
check("found again near, 2.5 s later: a new person", ident.seen(3.6, (0.55, 0.42)) == 2)
ident.lost()
check("found again at once, far away: a new person", ident.seen(3.7, (0.90, 0.42)) == 3 and ident.reids == 1)
never = bridge.Identity(0.0, 0.15)
never.seen(0.0, (0.5, 0.5))
never.lost()
check("--reid-timeout 0: never the same", never.seen(0.0001, (0.5, 0.5)) == 2)

# only the bridge's own lines: what a library writes to descriptor 2 is dropped
prog = ("import importlib.machinery as m, importlib.util as u, os, sys\n"
        "l = m.SourceFileLoader('b', %r); s = u.spec_from_loader('b', l); b = u.module_from_spec(s); l.exec_module(b)\n"
        "b.quiet_libraries(len(sys.argv) > 1)\n"
        "os.write(2, b'W0000 a native library says something\\n')\n"
        "print('sodnf-bridge-mediapipe: our line', file=sys.stderr)\n") % SCRIPT
quiet = subprocess.run([sys.executable, "-c", prog], capture_output=True, text=True)
loud = subprocess.run([sys.executable, "-c", prog, "verbose"], capture_output=True, text=True)
check("quiet: only our line", quiet.stderr == "sodnf-bridge-mediapipe: our line\n")
check("--verbose: the library's line too", "native library" in loud.stderr and "our line" in loud.stderr)

# what reaches the terminal: no control character of a name or an option
check("shown(): an escape in a name shown as ?", bridge.shown("a\x1b[2Jb\nc") == "a?[2Jb?c")
for args in (["--camera", "99999"], ["--camera", "-1"], ["--video", "/nonexistent/\x1b[31mred.avi"],
             ["--camera", "\x1b[2J"]):
    r = subprocess.run([sys.executable, SCRIPT] + args, capture_output=True, text=True)
    check("%r: refused as usage (exit 2), no escape printed" % args, r.returncode == 2 and "\x1b" not in r.stderr)

print("bridge tests: %d passed, %d failed" % (passed, failed))
sys.exit(1 if failed else 0)
