"""The output checks of tests/extremes/run.sh: check.py CHECKS OUT.pfm STDOUT.

CHECKS is a comma-separated list: 'finite' (OUT exists, every value finite),
'psnr>=N' (STDOUT's "PSNR: X dB" line has X >= N, 'inf' above any N; implies
finite). Prints why a check fails, nothing when all pass."""
import math
import re
import struct
import sys


def read_pfm(path):
    data = open(path, "rb").read()
    head = data.split(b"\n", 3)
    kind, size, scale = head[0], head[1].split(), float(head[2])
    ch = {b"Pf": 1, b"PF": 3}[kind]
    w, h = int(size[0]), int(size[1])
    n = w * h * ch
    return struct.unpack(("<" if scale < 0 else ">") + "%df" % n, head[3][:4 * n])


def main():
    checks, out, stdout = sys.argv[1].split(","), sys.argv[2], sys.argv[3]
    why = []
    for c in checks:
        if c in ("finite",) or c.startswith("psnr>="):
            try:
                vals = read_pfm(out)
            except (OSError, KeyError, ValueError, IndexError, struct.error) as e:
                why.append("OUT unreadable: %s" % e)
                continue
            bad = sum(1 for v in vals if not math.isfinite(v))
            if bad:
                why.append("%d of %d output values are not finite" % (bad, len(vals)))
        if c.startswith("psnr>="):
            bound = float(c[len("psnr>="):])
            m = re.search(r"^PSNR: (\S+) dB", open(stdout).read(), re.M)
            if not m:
                why.append("no PSNR line")
            elif m.group(1) != "inf" and not float(m.group(1)) >= bound:
                why.append("PSNR %s dB, expected >= %g" % (m.group(1), bound))
        elif c != "finite":
            why.append("unknown check '%s'" % c)
    if why:
        print("; ".join(why))


main()
