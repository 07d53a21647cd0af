#!/usr/bin/env python3
"""Writes the bad-input corpus: one folder per case, each with a campaign.ini,
its run logs and an `expect` file (first line: the exit code; each further
line: a text the error message must contain). Run from this folder; only
needed to regenerate the corpus (the files are committed)."""
import math, os, shutil

W, U, L = 0.3768, 0.5848, 8.125

SHIP = """[ship]
name = Esso Osaka 1:40
lpp = 8.125
beam = 1.325
draught = 0.545
mass = 4875.7
radius_of_gyration = 2.03
"""

def sway_rows(n=240, rate=4.0, ya=0.2, yaw_amp=0.0):
    rows = []
    for i in range(n):
        t = i / rate
        y = ya * math.sin(W * t)
        psi = yaw_amp * math.cos(W * t)
        v = ya * W * math.cos(W * t)
        Y = -12.0 * v / U * 10 + 0.3 * math.sin(W * t)
        N = -40.0 * v / U + 0.2 * math.sin(W * t)
        rows.append([t, U, y, psi, -1.5, Y, N])
    return rows

def fmt(rows):
    return "".join(",".join("%.6g" % x for x in r) + "\n" for r in rows)

HEADER = "time,U,y,psi,X,Y,N\n"

def case(name, expect, campaign, logs, encoding="utf-8"):
    d = name
    if os.path.isdir(d):
        shutil.rmtree(d)
    os.makedirs(d)
    with open(os.path.join(d, "campaign.ini"), "w") as f:
        f.write(campaign)
    for fn, text in logs.items():
        os.makedirs(os.path.dirname(os.path.join(d, fn)), exist_ok=True)
        with open(os.path.join(d, fn), "w", encoding=encoding) as f:
            f.write(text)
    with open(os.path.join(d, "expect"), "w") as f:
        f.write("\n".join(expect) + "\n")

def campaign(runs, extra="", channels=""):
    return "[campaign]\nname = bad input case\n" + extra + "\n" + SHIP + "\n[channels]\n" + channels + "\n" + runs

RUN_C = "[run C1]\nfile = run.csv\nmode = C\nh_T = 11.9\nspeed = 0.5848\nfrequency = 0.3768\n"
good = HEADER + fmt(sway_rows())

rows = sway_rows()
lines = good.splitlines(True)

# ---- run logs ----
case("ragged_row", ["2", "run.csv:12:7:", "ragged row: 6 fields where the header has 7"],
     campaign(RUN_C), {"run.csv": "".join(lines[:11]) + lines[11].rsplit(",", 1)[0] + "\n" + "".join(lines[12:])})
case("text_in_number", ["2", "run.csv:21:6:", "column 'Y': expected a finite decimal number, found '1.2.3'"],
     campaign(RUN_C), {"run.csv": "".join(lines[:20]) + ",".join(lines[20].split(",")[:5] + ["1.2.3"] + lines[20].split(",")[6:]) + "".join(lines[21:])})
case("nan_value", ["2", "run.csv:31:7:", "found 'NaN'"],
     campaign(RUN_C), {"run.csv": "".join(lines[:30]) + ",".join(lines[30].split(",")[:6] + ["NaN\n"]) + "".join(lines[31:])})
case("inf_value", ["2", "run.csv:41:5:", "found 'inf'"],
     campaign(RUN_C), {"run.csv": "".join(lines[:40]) + ",".join(lines[40].split(",")[:4] + ["inf"] + lines[40].split(",")[5:]) + "".join(lines[41:])})
case("empty_field", ["2", "run.csv:9:3:", "empty field in column 'y'"],
     campaign(RUN_C), {"run.csv": "".join(lines[:8]) + ",".join(lines[8].split(",")[:2] + [""] + lines[8].split(",")[3:]) + "".join(lines[9:])})
r = [list(x) for x in rows]; r[50][0] = r[49][0] - 0.1
case("time_backwards", ["2", "run.csv:52:1:", "time goes backwards", "time stamps must increase"],
     campaign(RUN_C), {"run.csv": HEADER + fmt(r)})
r = [list(x) for x in rows]; r[60][0] = r[59][0]
case("time_repeats", ["2", "run.csv:62:1:", "time repeats"],
     campaign(RUN_C), {"run.csv": HEADER + fmt(r)})
r = [x for i, x in enumerate(rows) if not (100 <= i < 104)]
case("gap_in_sampling", ["2", "run.csv:102:1:", "gap in the sampling", "samples missing"],
     campaign(RUN_C), {"run.csv": HEADER + fmt(r)})
case("empty_log", ["2", "run.csv:", "empty file: no header row"], campaign(RUN_C), {"run.csv": ""})
case("header_only_log", ["2", "run.csv:1:", "no data rows"], campaign(RUN_C), {"run.csv": HEADER})
case("missing_log_file", ["2", "run.csv:", "cannot open"], campaign(RUN_C), {})
case("missing_channel", ["2", "run.csv:1:", "missing channel", "needs 'Y' (the sway force)"],
     campaign(RUN_C), {"run.csv": "time,U,y,psi,X,N\n" + fmt([[x[0], x[1], x[2], x[3], x[4], x[6]] for x in rows])})
case("missing_mapped_channel", ["2", "run.csv:1:", "no column 'Fy', as mapped in", "closest: 'Y'", "fix the [channels] line: Y = Y N",
                                "has fields: 'time', 'U', 'y', 'psi', 'X', 'Y', 'N'"],
     campaign(RUN_C, channels="Y = Fy N\n"), {"run.csv": good})
case("duplicated_channel", ["2", "run.csv:1:8:", "column 'Y' appears twice"],
     campaign(RUN_C), {"run.csv": "time,U,y,psi,X,Y,N,Y\n" + fmt([x + [x[5]] for x in rows])})
case("too_short_record", ["2", "too short", "skipped period"],
     campaign(RUN_C), {"run.csv": HEADER + fmt(sway_rows(n=80))})
case("wrong_frequency", ["2", "no frequency of the sway channel", "is the frequency right?"],
     campaign(RUN_C.replace("0.3768", "0.25")), {"run.csv": good})
case("mode_mismatch_yaw_in_sway", ["2", "declared mode C (pure sway)", "yaw angle oscillates", "does not match the mode"],
     campaign(RUN_C), {"run.csv": HEADER + fmt(sway_rows(yaw_amp=0.1))})
case("mode_mismatch_static_sways", ["2", "declared mode A (static drift)", "sway position moves"],
     campaign(RUN_C.replace("mode = C", "mode = A")), {"run.csv": good})
case("mode_mismatch_no_yaw", ["2", "declared mode D (yaw)", "yaw amplitude", "does not match the mode"],
     campaign(RUN_C.replace("mode = C", "mode = D")), {"run.csv": good})

# ---- campaign files ----
case("unknown_mode", ["2", "campaign.ini:16:8:", "unknown mode 'Q'"],
     campaign(RUN_C.replace("mode = C", "mode = Q")), {"run.csv": good})
case("unknown_unit", ["2", "campaign.ini:13:8:", "unknown length unit 'inch'"],
     campaign(RUN_C, channels="sway = y inch\n"), {"run.csv": good})
case("unknown_key", ["2", "campaign.ini:6:", "unknown key 'lengt' in [ship]"],
     campaign(RUN_C).replace("lpp = 8.125", "lengt = 8.125"), {"run.csv": good})
case("unknown_section", ["2", "campaign.ini:", "unknown section [shipp]"],
     campaign(RUN_C).replace("[ship]", "[shipp]"), {"run.csv": good})
case("bad_number_in_campaign", ["2", "campaign.ini:6:7:", "[ship] lpp: expected a finite number, found '8.1x'"],
     campaign(RUN_C).replace("lpp = 8.125", "lpp = 8.1x"), {"run.csv": good})
case("missing_ship_particular", ["2", "[ship] needs a positive mass"],
     campaign(RUN_C).replace("mass = 4875.7\n", ""), {"run.csv": good})
case("no_runs", ["2", "no runs"], campaign(""), {})
case("duplicate_run", ["2", "section [run C1] is given twice, at lines 14 and 21"], campaign(RUN_C + "\n" + RUN_C), {"run.csv": good})
case("run_without_frequency", ["2", "run 'C1' is dynamic and needs a positive frequency"],
     campaign(RUN_C.replace("frequency = 0.3768\n", "")), {"run.csv": good})
case("syntax_error", ["2", "campaign.ini:3:1:", "expected '[section]', 'key = value'"],
     campaign(RUN_C).replace("name = bad input case\n", "name = bad input case\nthis line is not ini\n"), {"run.csv": good})
case("runs_csv_ragged", ["2", "runs.csv:3:", "ragged row"],
     campaign("", extra="runs = runs.csv\n"),
     {"runs.csv": "id,file,mode,h_T,speed,frequency [rad/s]\nC1,run.csv,C,11.9,0.5848,0.3768\nC2,run.csv,C,11.9\n", "run.csv": good})
case("runs_csv_bad_unit", ["2", "runs.csv:2:6:", "unknown angular frequency unit 'rpm'"],
     campaign("", extra="runs = runs.csv\n"),
     {"runs.csv": "id,file,mode,h_T,speed,frequency [rpm]\nC1,run.csv,C,11.9,0.5848,0.3768\n", "run.csv": good})
# ---- messages that name the cause (issue 13): found fields, names tried, closest, the fix ----
case("missing_channel_lists_fields", ["2", "run.csv:1:", "needs 'time' (the time stamps)", "names tried: time, Time, t",
                                      "closest: 'Zeit'", "add to [channels]: time = Zeit s", "has fields: 'Zeit', 'U', 'y'"],
     campaign(RUN_C), {"run.csv": "Zeit,U,y,psi,X,Y,N\n" + fmt(rows)})
case("missing_channel_invisible", ["2", "names tried: time, Time, t", "'time\\xC2\\xA0'", 'add to [channels]: time = "time\u00a0" s'],
     campaign(RUN_C), {"run.csv": "time\u00a0,U,y,psi,X,Y,N\n" + fmt(rows)})
case("missing_channel_numbered", ["2", "no column '#9'", "fix the [channels] line: time = #1 s", "the file (no header row) has fields: '#1', '#2'"],
     campaign(RUN_C, extra="", channels="time = #9 s\n").replace("[channels]", "[logs]\nheader = none\n\n[channels]"),
     {"run.csv": fmt(rows)})
case("header_unit_contradicts_map", ["2", "channel 'Y' is mapped in kN", "says N (header)", "contradict"],
     campaign(RUN_C, channels='Y = "Y [N]" kN\n'), {"run.csv": "time,U,y,psi,X,Y [N],N\n" + fmt(rows)})
case("header_unit_unknown", ["2", "the unit 'V' of column 'Y [V]'", "is not a force unit", 'Y = "Y [V]" N FACTOR'],
     campaign(RUN_C), {"run.csv": "time,U,y,psi,X,Y [V],N\n" + fmt(rows)})
case("header_latin1", ["2", "run.csv:1:", "the header is not UTF-8: byte \\xB0 at column 15", "encoding = latin1"],
     campaign(RUN_C), {"run.csv": "time,U,y,psi [\u00b0],X,Y,N\n" + fmt(rows)}, encoding="latin-1")
case("runs_csv_unknown_column", ["2", "runs.csv:1:6:", "unknown column 'drfit'", "closest known 'drift'",
                                 "found fields: 'id', 'file', 'mode', 'h_T', 'speed', 'drfit'"],
     campaign("", extra="runs = runs.csv\n"),
     {"runs.csv": "\ufeffid,file,mode,h_T,speed,drfit [deg],frequency [rad/s]\nC1,run.csv,C,11.9,0.5848,0,0.3768\n", "run.csv": good})
case("decimal_comma_with_comma_separator", ["2", "decimal = , needs a separator other than the comma"],
     campaign(RUN_C).replace("[channels]", "[logs]\ndecimal = ,\n\n[channels]"), {"run.csv": good})
case("skip_lines_past_the_end", ["2", "all skipped (skip_lines = 400)"],
     campaign(RUN_C).replace("[channels]", "[logs]\nskip_lines = 400\n\n[channels]"), {"run.csv": good})
case("missing_campaign_file", ["2", "nothing-here.ini", "cannot open: No such file or directory"], "", {})
os.remove("missing_campaign_file/campaign.ini")
with open("missing_campaign_file/args", "w") as f:
    f.write("nothing-here.ini\n")

# ---- issue 18: duplicates, folders, NUL and control bytes ----
case("duplicate_section", ["2", "campaign.ini:21:1:", "section [ship] is given twice, at lines 4 and 21"],
     campaign(RUN_C) + "\n[ship]\nlpp = 16.25\n", {"run.csv": good})
case("duplicate_key", ["2", "campaign.ini:7:1:", "[ship] lpp is given twice, at lines 6 and 7"],
     campaign(RUN_C).replace("lpp = 8.125\n", "lpp = 8.125\nlpp = 16.25\n"), {"run.csv": good})
case("indented_continuation", ["2", "campaign.ini:7:1:", "an indented line continues the value of 'lpp' (line 6)"],
     campaign(RUN_C).replace("beam = 1.325", "  beam = 1.325"), {"run.csv": good})
case("campaign_is_folder", ["2", "is a folder, not a file", "give the campaign file inside it"], "", {"sub/campaign.ini": ""})
os.remove("campaign_is_folder/campaign.ini")
with open("campaign_is_folder/args", "w") as f:
    f.write("sub\n")
case("runs_csv_nul_in_path", ["2", "runs.csv:2:", "a NUL byte at byte 7 of the line"],
     campaign("", extra="runs = runs.csv\n"),
     {"runs.csv": "id,file,mode,h_T,speed,frequency [rad/s]\nC1,run\0.csv,C,11.9,0.5848,0.3768\n", "run.csv": good})
case("runs_csv_control_in_path", ["2", "runs.csv:2:2:", "control character (byte 0x1b at position 4)"],
     campaign("", extra="runs = runs.csv\n"),
     {"runs.csv": "id,file,mode,h_T,speed,frequency [rad/s]\nC1,run\x1b.csv,C,11.9,0.5848,0.3768\n", "run.csv": good})

# ---- issue 14: steady-force tables (docs/campaign-format.md) ----
TABLE = campaign("", extra="runs = runs.csv\n")
case("steady_table_force_unit", ["2", "runs.csv:1:7:", "column 'Y': 'deg' is a unit of angle, not of force: Y takes N, kN, kgf"],
     TABLE, {"runs.csv": "id,mode,h_T,speed [m/s],drift [deg],X [N],Y [deg],N [N*m]\nA1,A,11.9,0.5848,4,-0.5,12.1,30.2\n"})
case("steady_table_X_and_X_primed", ["2", "runs.csv:3:9:", "both X and X' are given"],
     TABLE, {"runs.csv": "id,mode,h_T,speed [m/s],drift [deg],X [N],Y [N],N [N*m],X'\n"
                         "A1,A,11.9,0.5848,4,-0.5,12.1,30.2,\nA2,A,11.9,0.5848,8,-0.9,24.5,61.0,-0.00004\n"})
case("steady_table_dynamic_mode", ["2", "runs.csv:2:8:", "run 'C1' is mode C (pure sway), a dynamic mode, but gives steady forces",
                                   "give this run's log in 'file' instead"],
     TABLE, {"runs.csv": "id,mode,h_T,speed [m/s],frequency [rad/s],sway_amplitude [m],file,Y [N],N [N*m],X [N]\n"
                         "C1,C,11.9,0.5848,0.3768,0.2,,12.1,30.2,-0.5\n"})
case("steady_table_neither_file_nor_forces", ["2", "runs.csv:3:6:", "run 'A2' has neither a log (file) nor steady forces"],
     TABLE, {"runs.csv": "id,mode,h_T,speed [m/s],drift [deg],file,X [N],Y [N],N [N*m]\n"
                         "A1,A,11.9,0.5848,4,,-0.5,12.1,30.2\nA2,A,11.9,0.5848,8,,,,\n"})
# ---- runs whose channels contradict their mode (issue 14) ----
def static_rows(n=300, rate=5.0, drift_deg=8.0, rudder_deg=0.0, yaw_rate_deg=None, seed=7):
    """A static drift run with a little noise: time, U, psi [deg], delta [deg],
    X, Y, N (and r [deg/s] when yaw_rate_deg is given)."""
    import random
    g = random.Random(seed)
    rows = []
    for i in range(n):
        t = i / rate
        row = [t, U + 0.0005 * g.gauss(0, 1), drift_deg + 0.01 * g.gauss(0, 1), rudder_deg,
               -16.0 + 0.2 * g.gauss(0, 1), 400.0 + 0.5 * g.gauss(0, 1), 800.0 + 2 * g.gauss(0, 1)]
        if yaw_rate_deg is not None:
            row.append(yaw_rate_deg + 0.02 * g.gauss(0, 1))
        rows.append(row)
    return rows

STATIC_HEADER = "time,U,psi,delta,X,Y,N\n"
RUN_A = "[run A1]\nfile = run.csv\nmode = A\nh_T = 11.9\nspeed = 0.5848\ndrift = 8\n"
ANGLES_DEG = "yaw = psi deg\nrudder = delta deg\n"
case("contradiction_rudder_in_static_drift",
     ["2", "run 'A1' is declared mode A (static drift)", "its logged rudder angle is 10 deg on average",
      "its fit has no rudder term", "a static drift and rudder run is mode G"],
     campaign(RUN_A, channels=ANGLES_DEG), {"run.csv": STATIC_HEADER + fmt(static_rows(rudder_deg=10.0))})
case("contradiction_nominal_rudder_in_static_drift",
     ["2", "run 'A1' is declared mode A (static drift)", "the runs list gives it a rudder angle of 5 deg",
      "mode G"],
     campaign(RUN_A + "rudder = 5\n", channels=ANGLES_DEG), {"run.csv": STATIC_HEADER + fmt(static_rows())})
case("contradiction_drift_in_static_rudder",
     ["2", "run 'A1' is declared mode B (static rudder)", "its logged yaw angle gives a drift angle of 8 deg",
      "mode G"],
     campaign(RUN_A.replace("mode = A", "mode = B").replace("drift = 8\n", "rudder = 10\n"), channels=ANGLES_DEG),
     {"run.csv": STATIC_HEADER + fmt(static_rows(rudder_deg=10.0))})
case("contradiction_yaw_rate_in_static",
     ["2", "run 'A1' is declared mode A (static drift)", "its logged yaw rate is 1.501 deg/s on average",
      "r' = r L/U", "its fit has no yaw-rate term", "mode H"],
     campaign(RUN_A, channels=ANGLES_DEG + "yaw_rate = r deg/s\n"),
     {"run.csv": STATIC_HEADER.replace("\n", ",r\n") + fmt(static_rows(yaw_rate_deg=1.5))})
r = [list(x) for x in rows]; r[150][4] = 1e308
case("force_overflow_dynamic",
     ["2", "run 'C1': the force channels cannot be fitted", "the largest sample is X = 1e+308 at t = 37.5 s",
      "corrupt or overflowing sample"],
     campaign(RUN_C), {"run.csv": HEADER + fmt(r)})
case("no_motion_in_sway", ["2", "run 'C1' is declared mode C (pure sway) but its sway amplitude is 0 m",
                           "threshold 0.01016 m", "does not match the mode"],
     campaign(RUN_C), {"run.csv": HEADER + fmt(sway_rows(ya=0.0))})
surge = [[i / 4.0, U, 0.0, 0.0, -1.5 + 0.3 * math.sin(W * i / 4.0), 0.1, 0.2] for i in range(240)]
case("no_motion_in_surge", ["2", "run 'C1' is declared mode F (surge) but its surge amplitude is",
                            "threshold 0.01016 m", "does not match the mode"],
     campaign(RUN_C.replace("mode = C", "mode = F")), {"run.csv": HEADER + fmt(surge)})
