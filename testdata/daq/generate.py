#!/usr/bin/env python3
"""Writes the DAQ-format fixtures of issue 13 (docs/campaign-format.md, "Run
logs as labs write them"): one pure-sway run of the Esso Osaka model at 1:40
(V = 0.5848 m/s, omega = 0.3768 rad/s, y0a = 0.2 m, 60 s at 10 Hz), with
forces from the linear deep-water derivatives and a deterministic noise,
written as
  reference.csv   the clean comma-separated log pmm has always read
  a-carriage.txt  a carriage-PMM ASCII export: free-text preamble, no header,
                  blank-aligned columns known by their number
  b-excel.csv     a European Excel export: BOM, ';', decimal comma
  d-gauges.csv    two sway gauges (kgf) 1.85 m fore and aft of the
                  dynamometer, 0.1 m forward of midship, X in kgf, all with
                  zero offsets; d-zero.csv is the zero run at rest
  e-cycle.csv     one averaged cycle of the same run, noise-free (SIMMAN 2014
                  delivery form), 100 samples over [0, T)
  f-fourier.csv   the Fourier coefficients of the same run, from the
                  derivatives in closed form
each with its campaign (*.ini). Fixture (c), the same run at 1 kHz for 600 s
in 40 columns with noise (about 175 MB), is not committed: tests/test_daq_1khz.c
writes it at test time into its scratch folder. The format-only variants hold the same
digits as the reference, so their harmonics agree to 1e-9; the gauge
variant agrees to the 9 digits its gauges are written with.
Run from this folder; the files are committed."""
import math

W, U, L, RHO, M = 0.3768, 0.5848, 8.125, 1000.0, 4875.7
YV, YVD, NV, NVD = -2090e-5, -1694e-5, -910e-5, -28.2e-5
KGF = 9.80665
Q = 0.5 * RHO * U * U

seed = 12345
def noise():
    """A uniform deviate in [-0.5, 0.5) from a 64-bit LCG (deterministic)."""
    global seed
    seed = (seed * 6364136223846793005 + 1442695040888963407) % 2**64
    return (seed >> 11) / 2.0**53 - 0.5

rows = []
for i in range(600):
    t = i / 10.0
    y = 0.2 * math.sin(W * t)
    v = 0.2 * W * math.cos(W * t)
    vd = -0.2 * W * W * math.sin(W * t)
    X = -0.01 * Q * L * L + 0.5 * noise()
    Y = Q * L * L * (YV * v / U + YVD * vd * L / (U * U)) - M * vd + 0.5 * noise()
    N = Q * L ** 3 * (NV * v / U + NVD * vd * L / (U * U)) + 2.0 * noise()
    rows.append((t, U + 0.0005 * noise(), y, 0.0, X, Y, N))

def num(x):
    return "%.10g" % x

# the model's particulars as the shipped campaign states them (their one home)
with open("../esso-osaka/campaign/campaign.ini") as f:
    SHIP = "[ship]\nname = Esso Osaka 1:40\n" + "".join(
        l for l in f if l.split(" = ")[0] in ("lpp", "beam", "draught", "mass", "radius_of_gyration", "xg"))
RUN = "mode = C\nh_T = 11.9\nspeed = 0.5848\nfrequency = 0.3768\nsway_amplitude = 0.2\n"

def campaign(name, text):
    with open(name, "w") as f:
        f.write(text)

with open("reference.csv", "w") as f:
    f.write("# pure sway, the reference layout\ntime,U,y,psi,X,Y,N\n")
    for r in rows:
        f.write(",".join(num(x) for x in r) + "\n")
campaign("reference.ini", "[campaign]\nname = DAQ fixtures: reference\nforces_include_inertia = yes\n\n" + SHIP +
         "\n[run REF]\nfile = reference.csv\n" + RUN)

with open("a-carriage.txt", "w") as f:
    f.write("PMM carriage data acquisition, channel export\nModel 1:40 tanker, test 17\n"
            "Date 1979-06-14  operator: J. Doe\nchannels: t U y psi Fx Fy Mz (SI)\n")
    for r in rows:
        f.write("  ".join("%14s" % num(x) for x in r) + "\n")
campaign("a-carriage.ini", "[campaign]\nname = DAQ fixtures: carriage ASCII export\nforces_include_inertia = yes\n\n" + SHIP +
         "\n[logs]\nskip_lines = 4\nheader = none\nseparator = whitespace\n\n"
         "[channels]\ntime = #1 s\nspeed = #2 m/s\nsway = #3 m\nyaw = #4 rad\nX = #5 N\nY = #6 N\nN = #7 N*m\n"
         "\n[run A]\nfile = a-carriage.txt\n" + RUN)

with open("b-excel.csv", "w", encoding="utf-8-sig") as f:
    f.write("Zeit [s];U [m/s];y [m];psi [rad];X [N];Y [N];N [N*m]\n")
    for r in rows:
        f.write(";".join(num(x).replace(".", ",") for x in r) + "\n")
campaign("b-excel.ini", "[campaign]\nname = DAQ fixtures: European Excel export\nforces_include_inertia = yes\n\n" + SHIP +
         "\n[logs]\ndecimal = ,\n\n[channels]\ntime = Zeit\n\n[run B]\nfile = b-excel.csv\n" + RUN)

A, XD, Z = 1.85, 0.1, (0.8, -1.3, 2.1)
with open("d-gauges.csv", "w") as f, open("d-zero.csv", "w") as z:
    head = "time,U,y,psi,Fx_kgf,Y_fore,Y_aft\n"
    f.write(head)
    z.write(head)
    for i in range(50):
        z.write("%s,0,0,0,%s,%s,%s\n" % (num(i * 0.1), num(Z[0]), num(Z[1]), num(Z[2])))
    for r in rows:
        t, u, y, psi, X, Y, N = (float(num(x)) for x in r)
        nd = N - XD * Y
        y1, y2 = (Y + nd / A) / 2, (Y - nd / A) / 2
        f.write("%s,%s,%s,%s,%.12g,%.12g,%.12g\n" % (num(t), num(u), num(y), num(psi), X / KGF + Z[0],
                                                    y1 / KGF + Z[1], y2 / KGF + Z[2]))
campaign("d-gauges.ini", "[campaign]\nname = DAQ fixtures: two sway gauges in kgf\nforces_include_inertia = yes\n\n" + SHIP +
         "\n[gauges]\nY1 = Y_fore kgf\nY2 = Y_aft kgf\n\n[channels]\nX = Fx_kgf kgf\nY = Y1 + Y2\nN = 1.85*Y1 - 1.85*Y2\n"
         "\n[preprocess]\ndynamometer_x = 0.1 m\nzero = d-zero.csv\n\n[run D]\nfile = d-gauges.csv\n" + RUN)

def clean(t):
    v = 0.2 * W * math.cos(W * t)
    vd = -0.2 * W * W * math.sin(W * t)
    return (t, U, 0.2 * math.sin(W * t), 0.0, -0.01 * Q * L * L,
            Q * L * L * (YV * v / U + YVD * vd * L / (U * U)) - M * vd,
            Q * L ** 3 * (NV * v / U + NVD * vd * L / (U * U)))

T = 2 * math.pi / W
with open("e-cycle.csv", "w") as f:
    f.write("# one averaged cycle, t in [0, T)\ntime,U,y,psi,X,Y,N\n")
    for i in range(100):
        f.write(",".join("%.15g" % x for x in clean(T * i / 100)) + "\n")
campaign("e-cycle.ini", "[campaign]\nname = DAQ fixtures: one averaged cycle\nforces_include_inertia = yes\n\n" + SHIP +
         "\n[run E]\nfile = e-cycle.csv\ninput = cycle\n" + RUN)

ya = 0.2
with open("f-fourier.csv", "w") as f:
    f.write("# x(t) = c0 + sum a_k cos(k w t) + b_k sin(k w t), t from the cycle's start\n")
    f.write("channel,unit,c0,a1,b1\n")
    f.write("speed,m/s,%.17g,0,0\n" % U)
    f.write("sway,m,0,0,%.17g\n" % ya)
    f.write("yaw,rad,0,0,0\n")
    f.write("X,N,%.17g,0,0\n" % (-0.01 * Q * L * L))
    f.write("Y,N,0,%.17g,%.17g\n" % (Q * L * L * YV * ya * W / U, -Q * L * L * YVD * L * ya * W * W / (U * U) + M * ya * W * W))
    f.write("N,N*m,0,%.17g,%.17g\n" % (Q * L ** 3 * NV * ya * W / U, -Q * L ** 3 * NVD * L * ya * W * W / (U * U)))
campaign("f-fourier.ini", "[campaign]\nname = DAQ fixtures: Fourier coefficients\nforces_include_inertia = yes\n\n" + SHIP +
         "\n[run F]\nfile = f-fourier.csv\ninput = fourier\n" + RUN)
