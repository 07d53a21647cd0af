#!/usr/bin/env python3
"""Writes testdata/check/five-faults: a campaign of seven pure-sway runs on
one clean log written seven ways, five of them with a different fault that
`pmm check` must report in one pass (exit 2), one with only a warning (an
upper-case header) and one clean. Run from this folder; the files are
committed."""
import math, os

W, U = 0.3768, 0.5848

def rows(n=240, rate=4.0, ya=0.2):
    out = []
    for i in range(n):
        t = i / rate
        y = ya * math.sin(W * t)
        v = ya * W * math.cos(W * t)
        out.append([t, U, y, 0.0, -1.5, -120.0 * v / U + 0.3 * math.sin(W * t), -40.0 * v / U])
    return out

def body(rs):
    return "".join(",".join("%.6g" % x for x in r) + "\n" for r in rs)

d = "five-faults"
os.makedirs(d, exist_ok=True)
good = rows()
files = {
    "ok.csv": ("time,U,y,psi,X,Y,N\n" + body(good), "utf-8"),
    "upper.csv": ("TIME,U,y,PSI,X,Y,N\n" + body(good), "utf-8"),
    "no-time.csv": ("Zeit,U,y,psi,X,Y,N\n" + body(good), "utf-8"),
    "kilo.csv": ("time,U,y,psi,X,Y [kN],N\n" + body(good), "utf-8"),
    "latin1.csv": ("time,U,y,psi [\u00b0],X,Y,N\n" + body(good), "latin-1"),
    "backwards.csv": ("time,U,y,psi,X,Y,N\n" + body(good[:50] + [good[48]] + good[51:]), "utf-8"),
}
for name, (text, enc) in files.items():
    with open(os.path.join(d, name), "w", encoding=enc) as f:
        f.write(text)

runs = [("OK", "ok.csv"), ("UPPER", "upper.csv"), ("NOTIME", "no-time.csv"), ("MISSING", "missing.csv"),
        ("KILO", "kilo.csv"), ("LATIN1", "latin1.csv"), ("BACK", "backwards.csv")]
with open(os.path.join(d, "campaign.ini"), "w") as f:
    f.write("# pmm check must report the five faults of this campaign at once:\n"
            "# NOTIME (no time column), MISSING (no log), KILO (the header's kN against\n"
            "# the map's N), LATIN1 (a Latin-1 degree sign), BACK (time goes backwards);\n"
            "# UPPER only warns (TIME and PSI matched ignoring case).\n"
            "[campaign]\nname = five faults\n\n[ship]\nlpp = 8.125\nbeam = 1.325\ndraught = 0.545\n"
            "mass = 4875.7\nradius_of_gyration = 2.03\n\n[channels]\nY = Y N\n")
    for rid, fn in runs:
        f.write("\n[run %s]\nfile = %s\nmode = C\nh_T = 11.9\nspeed = 0.5848\nfrequency = 0.3768\n" % (rid, fn))

# ---- broken-channels: the silent cases of issue 14, on two logs of the
# shipped Esso Osaka campaign (a static drift run and a yaw run), each with
# one fault; `pmm harmonics` and `pmm check` must flag every faulty run and
# name the channel, the time and the value, and leave the clean runs ok ----
src = os.path.join("..", "esso-osaka", "campaign", "runs")

def log(name):
    with open(os.path.join(src, name)) as f:
        return f.read().splitlines(True)

def fault(lines, col, row, value):
    """Sets column col of data row `row` (0-based; "all": every row) to value."""
    head = next(i for i, l in enumerate(lines) if l.startswith("time"))
    j = lines[head].strip().split(",").index(col)
    out = lines[:head + 1]
    for k, l in enumerate(lines[head + 1:]):
        p = l.rstrip("\n").split(",")
        if row == "all" or row == k:
            p[j] = value
        out.append(",".join(p) + "\n")
    return out

d = "broken-channels"
os.makedirs(d, exist_ok=True)
A, D = log("h11.9-A03.csv"), log("h11.9-D05.csv")
dead = fault(fault(fault(A, "X", "all", "0"), "Y", "all", "0"), "N", "all", "0")
logs = {
    "static-ok.csv": A,
    "yaw-ok.csv": D,
    "yaw-spike-x.csv": fault(D, "X", 300, "2000"),          # t = 30 s; noise sd 0.2 N
    "yaw-spike-rudder.csv": fault(D, "delta", 300, "0.5"),  # rad (28.6 deg), t = 30 s
    "static-dead.csv": dead,                              # a dead dynamometer
    "static-overflow.csv": fault(A, "Y", 100, "1e308"),   # t = 10 s
}
for name, lines in logs.items():
    with open(os.path.join(d, name), "w") as f:
        f.write("".join(lines))
# the model's particulars as the shipped campaign states them (their one home)
with open(os.path.join("..", "esso-osaka", "campaign", "campaign.ini")) as f:
    particulars = "".join(l for l in f if l.split(" = ")[0] in ("lpp", "beam", "draught", "mass",
                                                               "radius_of_gyration", "xg", "rho"))
with open(os.path.join(d, "campaign.ini"), "w") as f:
    f.write("""# Six runs from the shipped Esso Osaka campaign: two clean, four with one fault each
# (written by testdata/check/generate.py; tests/e2e_quality.sh)
[campaign]
name = broken-channels
forces_include_inertia = yes

[ship]
""" + particulars + """
[analysis]
skip_periods = 1
""")
    static = "mode = A\nh_T = 11.9\nspeed = 0.5848\ndrift = -12\neta = 0.5\n"
    yaw = ("mode = D\nh_T = 11.9\nspeed = 0.5848\neta = 1\nsway_amplitude = 0.178660373591\n"
           "yaw_amplitude = 6.56669708168\nfrequency = 0.3768\n")
    for rid, name, body in [("STATIC-OK", "static-ok.csv", static), ("YAW-OK", "yaw-ok.csv", yaw),
                            ("SPIKE-X", "yaw-spike-x.csv", yaw), ("SPIKE-RUDDER", "yaw-spike-rudder.csv", yaw),
                            ("DEAD", "static-dead.csv", static), ("OVERFLOW", "static-overflow.csv", static)]:
        f.write("\n[run %s]\nfile = %s\n%s" % (rid, name, body))
