#!/usr/bin/env python3
"""Writes the small campaigns of tests/e2e_conditions.sh (run it from this folder).

Every run is steady (modes A, B) and its logs hold time, speed, X, Y, N. The forces follow a
known prime-system model evaluated at the run's own measured speed U:
  v' = -sin(beta), u' = cos(beta) - 1 (docs/harmonics.md), delta, eta
  X' = X0 + Xn eta + Xnn eta^2 + Xvv v'^2 + Xdd delta^2
  Y' = Yv v' + Yvvv v'^3 + Yd delta + Ydn delta eta
  N' = Nv v' + Nvvv v'^3 + Nd delta + Ndn delta eta
with a small deterministic scatter laid on the prime values (so that a campaign whose speeds
scatter has the same prime means as one whose speeds do not), then X = X' 1/2 rho U^2 L^2 and
N = N' 1/2 rho U^2 L^3.
  clean/           h_T 10, U 1.0 m/s: drift and rudder runs, speeds exact
  scatter/         the same runs with measured speeds scattered by +-0.4 % (nominal 1.0)
  mm-per-s/        clean, with run B3's speed column logged in mm/s (the map says m/s)
  underdetermined/ clean, plus h_T 1.5 with two drift runs only
  pooled/          a rudder series at five speeds at constant n = 10 rps, pooled into
                   [condition series] (U0 1.0 m/s, n0 10 rps) through eta = (n/n0)(U0/U),
                   with drift runs at U0
"""
import math, os

L, RHO, G = 2.0, 1000.0, 9.80665
M = dict(X0=-0.0120, Xn=-0.0030, Xnn=0.0150, Xvv=-0.0250, Xdd=-0.0060,
         Yv=-0.2500, Yvvv=-1.2000, Yd=0.0500, Ydn=0.0300,
         Nv=-0.0800, Nvvv=-0.1500, Nd=-0.0250, Ndn=-0.0150)
DRIFT = [-12, -8, -4, 0, 4, 8, 12]
RUDDER = [-30, -20, -10, 10, 20, 30]
SCATTER = [0.004, -0.003, 0.0, -0.004, 0.002, 0.0035, -0.002, 0.001, -0.0035, 0.004, -0.001, 0.003, -0.004]

def prime(beta, delta, eta):
    v = -math.sin(beta)
    X = M['X0'] + M['Xn'] * eta + M['Xnn'] * eta ** 2 + M['Xvv'] * v * v + M['Xdd'] * delta ** 2
    Y = M['Yv'] * v + M['Yvvv'] * v ** 3 + M['Yd'] * delta + M['Ydn'] * delta * eta
    N = M['Nv'] * v + M['Nvvv'] * v ** 3 + M['Nd'] * delta + M['Ndn'] * delta * eta
    return X, Y, N

def log(path, U, beta, delta, eta, speed_factor=1.0, seed=0):
    X, Y, N = prime(beta, delta, eta)
    q = 0.5 * RHO * U * U
    with open(path, 'w') as f:
        f.write('time [s],speed [m/s],X [N],Y [N],N [N*m]\n')
        for i in range(40):
            w = math.sin(1.7 * i + seed) * 2e-5   # scatter of the prime values, mean ~ 0
            f.write('%.2f,%.6f,%.6f,%.6f,%.6f\n' % (0.1 * i, U * speed_factor, (X + w) * q * L * L,
                                                   (Y - w) * q * L * L, (N + 0.5 * w) * q * L ** 3))

HEAD = """# Written by testdata/conditions/generate.py (%s); do not edit.
[campaign]
name = conditions-%s
runs = runs.csv
%s
[ship]
lpp = 2.0 m
beam = 0.3 m
draught = 0.1 m
mass = 40 kg
"""

def runs(folder, rows, extra_cols=''):
    with open(os.path.join(folder, 'runs.csv'), 'w') as f:
        f.write('id,file,mode,h_T,speed [m/s],drift [deg],rudder [deg]%s\n' % extra_cols)
        for r in rows:
            f.write(','.join(str(x) for x in r) + '\n')

def drift_rudder(folder, h_t=10, scatter=False, mm_run=None, prefix='', U0=1.0):
    rows, k = [], 0
    os.makedirs(os.path.join(folder, 'logs'), exist_ok=True)
    for j, b in enumerate(DRIFT):
        rid = '%sA%d' % (prefix, j + 1)
        U = U0 * (1 + SCATTER[k % len(SCATTER)] if scatter else 1)
        log(os.path.join(folder, 'logs', rid + '.csv'), U, math.radians(b), 0.0, 1.0, seed=k)
        rows.append((rid, 'logs/%s.csv' % rid, 'A', h_t, U0, b, 0)); k += 1
    for j, d in enumerate(RUDDER):
        rid = '%sB%d' % (prefix, j + 1)
        U = U0 * (1 + SCATTER[k % len(SCATTER)] if scatter else 1)
        log(os.path.join(folder, 'logs', rid + '.csv'), U, 0.0, math.radians(d), 1.0,
            1000.0 if rid == mm_run else 1.0, seed=k)
        rows.append((rid, 'logs/%s.csv' % rid, 'B', h_t, U0, 0, d)); k += 1
    return rows

def campaign(folder, text, rows, extra_cols=''):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, 'campaign.ini'), 'w') as f:
        f.write(text)
    runs(folder, rows, extra_cols)

for name, kw in (('clean', {}), ('scatter', {'scatter': True}), ('mm-per-s', {'mm_run': 'B3'})):
    rows = drift_rudder(name, **kw)
    campaign(name, HEAD % (name, name, ''), rows)

rows = drift_rudder('underdetermined')
os.makedirs('underdetermined/logs', exist_ok=True)
for j, b in enumerate((-8, 8)):
    rid = 'S%d' % (j + 1)
    log('underdetermined/logs/%s.csv' % rid, 1.0, math.radians(b), 0.0, 1.0, seed=j)
    rows.append((rid, 'logs/%s.csv' % rid, 'A', 1.5, 1.0, b, 0))
campaign('underdetermined', HEAD % ('underdetermined', 'underdetermined', ''), rows)

# the speed series: rudder runs at five speeds, n = 10 rps throughout, eta = (n/n0)(U0/U)
rows = []
os.makedirs('pooled/logs', exist_ok=True)
k = 0
for j, b in enumerate(DRIFT):
    rid = 'A%d' % (j + 1)
    U = 1.0 * (1 + SCATTER[k % len(SCATTER)])
    log('pooled/logs/%s.csv' % rid, U, math.radians(b), 0.0, 10 / 10 * (1.0 / U), seed=k)
    rows.append((rid, 'logs/%s.csv' % rid, 'A', '', 1.0, b, 0, 10, 'series')); k += 1
for s in (0.8, 0.9, 1.0, 1.1, 1.2):
    for d in (-20, 10, 30):
        rid = 'B%02.0f%+d' % (10 * s, d)
        U = s * (1 + SCATTER[k % len(SCATTER)])
        log('pooled/logs/%s.csv' % rid, U, 0.0, math.radians(d), 10 / 10 * (1.0 / U), seed=k)
        rows.append((rid, 'logs/%s.csv' % rid, 'B', '', s, 0, d, 10, 'series')); k += 1
campaign('pooled', (HEAD % ('pooled', 'pooled', '')) + """
[condition series]
h_T = 10
speed = 1.0 m/s
propeller_rate = 10 rps
pool = yes
""", rows, ',propeller_rate [rps],condition')
