#!/usr/bin/env python3
"""Cut a ULog file to a time window (and optionally to some topics), for the test fixtures.

  python3 scripts/cut_ulog.py IN.ulg OUT.ulg --from S --to S [--topics a,b,c] [--count]

Every definition, parameter, info, text, sync and dropout message is kept as it is; a data ('D')
message is kept when its timestamp (the u64 after the msg_id) is within [from, to] seconds of the
header's start time or is 0 (a topic without a clock), and, with --topics, when its subscription's topic is listed (the 'A' messages
of dropped topics are dropped too). Written independently of logs/ulog.cpp (struct only), so its
counts are the fixture tests' reference values: --count prints, per kept topic and instance, the
number of data messages and the first and last timestamps (us).
"""
import argparse
import struct
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("inp")
    ap.add_argument("out")
    ap.add_argument("--from", dest="t0", type=float, default=0.0)
    ap.add_argument("--to", dest="t1", type=float, default=1e12)
    ap.add_argument("--topics", default="")
    ap.add_argument("--count", action="store_true")
    a = ap.parse_args()
    b = open(a.inp, "rb").read()
    if b[:7] != b"ULog\x01\x12\x35":
        sys.exit("not a ULog file: " + a.inp)
    start = struct.unpack_from("<Q", b, 8)[0]
    lo, hi = start + int(round(a.t0 * 1e6)), start + int(round(a.t1 * 1e6))
    keep_topics = set(t for t in a.topics.split(",") if t)
    out = bytearray(b[:16])
    pos = 16
    subs = {}  # msg_id -> (topic, multi_id, keep)
    counts = {}
    data = 0
    nsubs = 0
    texts = 0
    while pos + 3 <= len(b):
        size, typ = struct.unpack_from("<HB", b, pos)
        end = pos + 3 + size
        if end > len(b):
            break  # a truncated last message is dropped, as the reader does
        msg = b[pos:end]
        t = chr(typ)
        keep = True
        if t == "B":
            m = bytearray(msg)
            m[3 + 16 : 3 + 40] = bytes(24)  # no appended data in the cut log
            msg = bytes(m)
        elif t == "A":
            multi, mid = struct.unpack_from("<BH", b, pos + 3)
            topic = b[pos + 6 : end].decode()
            k = not keep_topics or topic in keep_topics
            subs[mid] = (topic, multi, k)
            keep = k
            nsubs += k
        elif t == "D":
            mid, ts = struct.unpack_from("<HQ", b, pos + 3)
            topic, multi, k = subs.get(mid, ("?", 0, False))
            keep = k and (lo <= ts <= hi or ts == 0)  # stamped 0: a topic without a clock
            if keep:
                data += 1
                c = counts.setdefault((topic, multi), [0, ts, ts])
                c[0] += 1
                c[2] = ts
        if t in "LC":
            texts += 1
        if keep:
            out += msg
        pos = end
    open(a.out, "wb").write(out)
    print(f"{a.out}: {len(out)} bytes, {data} data messages, {nsubs} subscriptions, {texts} texts, start {start} us, window {lo}..{hi} us")
    if a.count:
        for (topic, multi), (n, f, l) in sorted(counts.items()):
            print(f"  {topic} [{multi}] {n} {f} {l}")


if __name__ == "__main__":
    main()
