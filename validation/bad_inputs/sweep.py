#!/usr/bin/env python3
"""Bad-input sweep over every command of the corrugation CLI.

Each command starts from a valid, fast invocation; one option at a time is replaced by
a bad value (NaN, infinities, signs, extremes, text, empty) and each file argument by a
bad file (missing, a device, a folder, empty, binary, not UTF-8, malformed, NaN). Every
run is classified:

  error      exit 1 or 2 with a message and no panic or internal-error text
  accepted   exit 0 and no non-finite number in what it printed or wrote
  nan-out    exit 0 but NaN, inf or a JSON null number in stdout or a written file
  internal   "Please report" in the message
  panic      exit 101 or "panicked at"
  hang       no exit within --timeout-s seconds (then SIGTERM; the stop time is shown)
  clobbered  a file the run was not asked to write changed or vanished

Accepted runs are listed with their values for review: many are legitimate (a seed of
0, a lateral shift of -1 mm). Usage:

  python3 validation/bad_inputs/sweep.py --bin target/release/corrugation [--only CMD]

Writes nothing outside a temporary folder; prints the counts and the list of runs
that were not errors.
"""
from __future__ import annotations

import argparse
import collections
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "examples"
MAN = ROOT / "validation" / "manchester_a22"

BAD_NUMBERS = ["nan", "inf", "-inf", "-1", "0", "1e308", "1e-300", "abc", ""]
BAD_LISTS = ["1,nan", "1,,2", ",", "1e308,1e308"]
NON_FINITE = re.compile(rb"\bNaN\b|(?<![A-Za-z_\"])-?inf(?![A-Za-z_\"])", re.I)
NULL_KEY = re.compile(rb'"(\w+)":\s*null\b')


def optional_keys() -> set[bytes]:
    """The JSON keys that may be null (no value, not a non-finite number): the list
    the library's own output guard uses (crates/corrugation/src/output.rs)."""
    text = (ROOT / "crates" / "corrugation" / "src" / "output.rs").read_text()
    block = text[text.index("OPTIONAL_KEYS"):]
    block = block[: block.index("];")]
    return {k.encode() for k in re.findall(r'^\s*"(\w+)",', block, re.M)}


OPTIONAL = optional_keys()


def bad_files(tmp: Path) -> dict[str, str]:
    """Bad inputs for a file argument, by name."""
    d = tmp / "badfiles"
    d.mkdir(exist_ok=True)
    files = {
        "empty": b"",
        "binary": bytes(range(256)) * 8,
        "not-utf8": b"speed_kmh\n50\n\xff\xfe\n60\n",
        "garbage": b"this is not the format at all\n[[[\n",
        "nan-csv": b"speed_kmh,distance_m,height_um,frequency_hz,real_m_per_n,imag_m_per_n\n"
        b"nan,nan,nan,nan,nan,nan\n1,1,1,1,1,1\n",
        "header-only": b"speed_kmh,distance_m,height_um\n",
        "toml-nan": b"name = \"x\"\n[speed]\nmean_kmh = nan\nsd_kmh = 3\n",
    }
    out = {}
    for name, data in files.items():
        p = d / f"{name}.csv"
        p.write_bytes(data)
        out[name] = str(p)
    out["missing"] = str(d / "missing.csv")
    out["device"] = "/dev/zero"
    out["folder"] = str(d)
    return out


def commands(tmp: Path) -> dict[str, list[str]]:
    """A valid, fast invocation per command. `OUT` is replaced by a fresh folder."""
    net = tmp / "net"
    return {
        "growth": ["growth", "--json"],
        "control": ["control", "--json"],
        "compliance": ["compliance", "--json"],
        "traction": ["traction", "--json"],
        "creep": ["creep", "--json"],
        "wheel-rail": ["wheel-rail", "--wheel-profile", str(MAN / "MBench_S1002_v3.prw"),
                       "--rail-profile", str(MAN / "MBench_UIC60_v3.prr"), "--side", "right",
                       "--lateral-shift-mm", "2", "--yaw-rad", "0", "--roll-rad", "0",
                       "--vertical-load-n", "1e5", "--json"],
        "simulate-2d": ["simulate-2d", "--profile", str(EX / "profile_00_months.csv"),
                        "--passes", "20", "--out", "OUT"],
        "simulate-3d": ["simulate-3d", "--sets", "1", "--passes", "1", "--out", "OUT"],
        "field": ["field", "--campaign", str(EX / "campaign.toml"), "--json"],
        "speeds": ["speeds", str(EX / "speeds.csv"), "--json"],
        "generate-examples": ["generate-examples", "--out", "OUT"],
        "generate-profile": ["generate-profile", "--spectrum", "cnossos-average",
                             "--length-m", "5", "--seed", "1", "--out", "OUT/p.csv", "--json"],
        "fit-receptance": ["fit-receptance", str(EX / "receptance" / "vertical_midspan.csv"),
                           "--json"],
        "wavelength": ["wavelength", "--json"],
        "generate-receptances": ["generate-receptances", "--out", "OUT"],
        "tune": ["tune", "--campaign", str(EX / "campaign.toml"), "--json"],
        "screen": ["screen", str(net / "network.csv"), "--strategies",
                   str(net / "strategies.toml"), "--out", "OUT", "--quiet"],
        "generate-network": ["generate-network", "--sites", "10", "--seed", "1", "--out", "OUT"],
        "design": ["design", "--json", "--starts", "2", "--pareto-points", "3"],
        "plan": ["plan", "--growth-rate", "1e-5", "--json"],
    }


def options_of(binary: str, command: str) -> list[tuple[str, str]]:
    """(flag, metavar) of every option of `command` that takes a value."""
    text = subprocess.run([binary, command, "--help"], capture_output=True, text=True).stdout
    found = []
    for m in re.finditer(r"^\s+(?:-\w, )?(--[\w-]+) [<\[]([^>\]]+)[>\]]", text, re.M):
        if m.group(1) not in ("--data-root",):
            found.append((m.group(1), m.group(2)))
    return found


def is_file_option(flag: str, metavar: str) -> bool:
    return metavar in ("FILE", "NETWORK") and flag not in ("--plot", "--spectrum-csv",
                                                           "--write-site", "--out")


def is_output_option(flag: str, metavar: str) -> bool:
    return flag in ("--out", "--plot", "--spectrum-csv", "--write-site", "--curves-out")


def writes_folder(command: str, flag: str) -> bool:
    return flag == "--curves-out" or (flag == "--out" and command != "generate-profile")


def replace(args: list[str], flag: str, value: str) -> list[str]:
    out = list(args)
    if flag in out:
        out[out.index(flag) + 1] = value
    else:
        out += [flag, value]
    return out


def snapshot(paths: list[Path]) -> dict[str, bytes | None]:
    return {str(p): (p.read_bytes() if p.is_file() else None) for p in paths}


def run(binary: str, args: list[str], out: Path, timeout_s: float, guarded: list[Path]):
    """One run: its outcome class and a short detail."""
    if out.exists():
        shutil.rmtree(out)
    args = [a.replace("OUT", str(out)) for a in args]
    before = snapshot(guarded)
    t0 = time.monotonic()
    p = subprocess.Popen([binary, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         cwd=out.parent, start_new_session=True)
    try:
        stdout, stderr = p.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGTERM)
        t1 = time.monotonic()
        try:
            p.communicate(timeout=5)
            stop = f"stopped {time.monotonic() - t1:.2f} s after SIGTERM"
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.communicate()
            stop = "ignored SIGTERM for 5 s"
        return "hang", stop
    elapsed = time.monotonic() - t0
    err = stderr.decode("utf-8", "replace").strip()
    first = err.splitlines()[0] if err else ""
    if snapshot(guarded) != before:
        return "clobbered", "a guarded file changed"
    if p.returncode == 101 or "panicked at" in err:
        return "panic", first[:160]
    if "Please report" in err:
        return "internal", first[:160]
    if p.returncode != 0:
        if p.returncode < 0:
            return "panic", f"signal {-p.returncode}"
        return ("error" if err else "panic"), first[:160]
    written = [stdout] + [f.read_bytes() for f in out.rglob("*")
                          if f.is_file() and f.suffix in (".csv", ".json")]
    for blob in written:
        m = NON_FINITE.search(blob)
        nulls = [n for n in NULL_KEY.finditer(blob) if n.group(1) not in OPTIONAL]
        m = m or (nulls[0] if nulls else None)
        if m:
            return "nan-out", blob[max(0, m.start() - 60): m.end() + 20].decode("utf-8", "replace")
    return "accepted", f"{elapsed:.2f} s"


def cases(binary: str, command: str, base: list[str], files: dict[str, str], tmp: Path):
    """(label, args) of every bad variant of one command."""
    for flag, metavar in options_of(binary, command):
        if is_output_option(flag, metavar):
            # A folder holding a user's file: a folder output may write beside it
            # and must leave it; a file output must refuse the folder. A folder
            # output given an existing file must refuse it (file outputs may
            # overwrite the file they are told to write, so they are not given it).
            targets = [("a folder with a user file", str(tmp / "userdir")),
                       ("/proc", "/proc/x/y"), ("a FIFO", str(tmp / "fifo")), ("empty", "")]
            if writes_folder(command, flag):
                targets.append(("an existing file", str(tmp / "victim.csv")))
            for label, value in targets:
                yield f"{flag} {label}", replace(base, flag, value)
        elif is_file_option(flag, metavar):
            for label, value in files.items():
                yield f"{flag} {label}", replace(base, flag, value)
        else:
            values = BAD_NUMBERS + (BAD_LISTS if "," in metavar or flag.endswith("-s")
                                    and "budgets" in flag else [])
            for value in values:
                yield f"{flag} {value!r}", replace(base, flag, value)
    positional = [a for a in base[1:2] if not a.startswith("-")]
    if positional:
        for label, value in files.items():
            yield f"<positional> {label}", [base[0], value, *base[2:]]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=str(ROOT / "target" / "release" / "corrugation"))
    ap.add_argument("--only", action="append")
    ap.add_argument("--timeout-s", type=float, default=60.0)
    ap.add_argument("--json-out")
    a = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="corr-sweep-"))
    try:
        subprocess.run([a.bin, "generate-network", "--sites", "12", "--seed", "3",
                        "--physical-fraction", "0.1", "--out", str(tmp / "net")],
                       check=True, capture_output=True)
        victim = tmp / "victim.csv"
        victim.write_text("user data\n")
        os.mkfifo(tmp / "fifo")
        (tmp / "userdir").mkdir()
        (tmp / "userdir" / "notes.txt").write_text("user notes\n")
        guarded = [victim, tmp / "userdir" / "notes.txt",
                   *sorted(EX.rglob("*.csv")), *sorted(EX.rglob("*.toml"))]
        files = bad_files(tmp)
        counts: dict[str, collections.Counter] = {}
        notable = []
        for command, base in commands(tmp).items():
            if a.only and command not in a.only:
                continue
            c = counts.setdefault(command, collections.Counter())
            for label, args in cases(a.bin, command, base, files, tmp):
                outcome, detail = run(a.bin, args, tmp / "run", a.timeout_s, guarded)
                victim.write_text("user data\n")
                (tmp / "userdir" / "notes.txt").write_text("user notes\n")
                c[outcome] += 1
                if outcome != "error":
                    notable.append((command, label, outcome, detail))
                    print(f"{outcome:9} {command} {label}: {detail}", flush=True)
        kinds = ["error", "accepted", "nan-out", "internal", "panic", "hang", "clobbered"]
        print("\n| command | " + " | ".join(kinds) + " |")
        print("|---|" + "---|" * len(kinds))
        total = collections.Counter()
        for command, c in counts.items():
            total.update(c)
            print(f"| {command} | " + " | ".join(str(c[k]) for k in kinds) + " |")
        print("| **all** | " + " | ".join(str(total[k]) for k in kinds) + " |")
        if a.json_out:
            Path(a.json_out).write_text(json.dumps(
                {"counts": {k: dict(v) for k, v in counts.items()},
                 "notable": notable}, indent=1))
        bad = sum(total[k] for k in kinds[2:])
        return 1 if bad else 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
