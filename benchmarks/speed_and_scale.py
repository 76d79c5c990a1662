"""Speed and scale on this machine, in one run: simulated aircraft-seconds per wall second.

1. arsim, one scenario: the Málaga ARS flow (Ts = 90 s, 4 aircraft to the gap, 10
   aircraft), flown alone (best of 3).
2. arsim, 100 scenarios batched in one Fleet (Ts 90-180 s, k 1-5, the aborting aircraft
   0-4, all ARS, flown to the last landing), and the same 100 flown one by one.
3. The wall time of the default ``arsim paper`` (a fresh process: imports, the 45 runs on
   every core, the figures and the report).
4. BlueSky 1.1 headless (bluesky-simulator, OpenAP performance) on the same flow as 1
   (exported with ``arsim export --format scn``) for the same simulated time, in its own
   process (it keeps global state), at its default 0.05 s step and at arsim's 1 s step
   (``DT 1``); skipped when it is not installed. The ratios are printed for both: at an
   equal step they compare the same number of steps.

What each timer counts: arsim, ``Simulation(...).run()`` (building the scenario, the
flight, ATC's planning and the records; not writing files); BlueSky, its ``sim.step()``
loop after ``IC`` and ``OP`` (not its start-up).

Aircraft-seconds count airborne aircraft times simulated seconds (arsim records each
airborne aircraft once per simulated second). Run: python benchmarks/speed_and_scale.py
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from arsim.exports import load_run
from arsim.exports.bluesky import to_scn
from arsim.performance import load_performance
from arsim.sim import Batch, Scenario, Simulation, SimulationResult, write_outputs
from timing import best_of

BLUESKY = """
import sys, time
import bluesky as bs
from bluesky import stack
bs.init(mode="sim", detached=True)
stack.stack("IC " + sys.argv[1])
stack.stack("OP")
if sys.argv[3] != "default":
    stack.stack("DT " + sys.argv[3])
end = float(sys.argv[2])
ac_seconds, last, start = 0.0, 0.0, time.perf_counter()
while bs.sim.simt < end:
    bs.sim.step()
    ac_seconds += bs.traf.ntraf * (bs.sim.simt - last)
    last = bs.sim.simt
print(ac_seconds, time.perf_counter() - start, bs.sim.simdt)
"""

MALAGA = Scenario(spacing_s=90.0, aircraft_to_gap=4, missed_approach="ars")


def line(label: str, aircraft_s: float, wall: float) -> float:
    rate = aircraft_s / wall
    print(f"{label:<46} {aircraft_s:10,.0f} aircraft-s in {wall:7.2f} s = {rate:10,.0f} /s")
    return rate


def hundred() -> list[Scenario]:
    return [
        Scenario(spacing_s=ts, aircraft_to_gap=k, missed_index=m, missed_approach="ars")
        for ts in (90.0, 120.0, 150.0, 180.0)
        for k in range(1, 6)
        for m in range(5)
    ]


def bluesky(result: SimulationResult, dt: str = "default") -> tuple[float, float, float] | str:
    """(aircraft-s, wall s, step s) of BlueSky on the flow of ``result``, or why not."""
    end = max(result.landed.values())
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        write_outputs(result, run_dir)
        scn = Path(tmp) / "malaga.scn"
        scn.write_text(to_scn(load_run(run_dir)))
        out = subprocess.run(
            [sys.executable, "-c", BLUESKY, str(scn), str(end), dt],
            capture_output=True,
            text=True,
            env={**os.environ, "HOME": tmp},
            cwd=tmp,
            check=False,
        )
    if out.returncode != 0:
        return " ".join(out.stderr.strip().splitlines()[-1:]) or "it did not run"
    ac_s, wall, dt = (float(v) for v in out.stdout.split()[-3:])
    return ac_s, wall, dt


def main() -> None:
    print(f"{os.cpu_count()} cores; Python {sys.version.split()[0]}")
    perf = load_performance("bada3", "A320", None)

    result = Simulation(MALAGA, performance=perf).run()
    wall = best_of(lambda: Simulation(MALAGA, performance=perf).run(), repeat=3)
    single = line("arsim, Málaga ARS flow, one scenario", len(result.records), wall)

    scenarios = hundred()
    start = time.perf_counter()
    results = Batch([Simulation(sc, performance=perf) for sc in scenarios]).run()
    wall = time.perf_counter() - start
    aircraft_s = sum(len(r.records) for r in results)
    batched = line("arsim, 100 scenarios batched in one Fleet", aircraft_s, wall)
    start = time.perf_counter()
    for sc in scenarios:
        Simulation(sc, performance=perf).run()
    line("arsim, the same 100 one by one", aircraft_s, time.perf_counter() - start)

    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        out = subprocess.run(
            ["arsim", "paper", "--out", tmp], capture_output=True, text=True, check=True
        )
        wall = time.perf_counter() - start
    study = re.search(r"in (\d+) s;", out.stdout)
    print(
        f"{'arsim paper (default, all cores)':<46} {wall:7.1f} s wall"
        + (f" (the study itself: {study.group(1)} s)" if study else "")
    )

    for step in ("default", "1.0"):
        other = bluesky(result, step)
        if isinstance(other, str):
            print(f"BlueSky: not measured ({other})")
            return
        ac_s, wall, dt = other
        reference = line(f"BlueSky headless, the same flow (step {dt:g} s)", ac_s, wall)
        print(f"ratio arsim (1 s step) / BlueSky ({dt:g} s step): {single / reference:.0f}x one "
              f"scenario, {batched / reference:.0f}x batched")  # fmt: skip


if __name__ == "__main__":
    main()
