#!/usr/bin/env python3
"""Subscribe to sodnfd's centroids and print one line per presentation.

    PYTHONPATH=$(PREFIX)/share/sodnf/python python3 centroids.py [LCM_URL]

The URL defaults to LCM's own (or $LCM_DEFAULT_URL); a recorded session
reads as file:///path/to/out.lcmlog and the program ends at its end (the
log is read with lcm.EventLog: LCM's file:// provider does not end
handle() at the end of a log in every release). Needs the `lcm` Python
module (pip install lcm) and the message classes `make install` puts
beside it.
"""
import sys

import lcm

from sodnf import centroid_t, status_t


def main():
    url = sys.argv[1] if len(sys.argv) > 1 else None
    lc = None if url and url.startswith("file://") else lcm.LCM(url) if url else lcm.LCM()
    seen = {"centroids": 0}

    def on_centroid(channel, data):
        m = centroid_t.decode(data)
        seen["centroids"] += 1
        state = "centre %.1f of %d" % (m.centre, m.field_size) if m.valid else "no valid peak"
        place = "place %d" % m.place if m.place >= 0 else "no place"
        print("presentation %d (%s): %s, region %d, %s, novelty %.3f"
              % (m.demo_index, m.label or "-", state, m.region_length, place, m.novelty))
        sys.stdout.flush()

    def on_status(channel, data):
        m = status_t.decode(data)
        print("status: %d frames, %d presentations" % (m.frames_received, m.presentations))

    if url and url.startswith("file://"):
        path = url[len("file://"):].split("?", 1)[0]
        handlers = {"SODNF_CENTROID": on_centroid, "SODNF_STATUS": on_status}
        try:
            for ev in lcm.EventLog(path, "r"):
                if ev.channel in handlers:
                    handlers[ev.channel](ev.channel, ev.data)
        except KeyboardInterrupt:
            pass
        print("%d centroids" % seen["centroids"])
        return
    lc.subscribe("SODNF_CENTROID", on_centroid)
    lc.subscribe("SODNF_STATUS", on_status)
    try:
        while True:
            lc.handle()
    except (IOError, OSError):
        pass  # the end of a file:// log
    except KeyboardInterrupt:
        pass
    print("%d centroids" % seen["centroids"])


if __name__ == "__main__":
    main()
