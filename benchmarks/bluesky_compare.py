"""The same Málaga flow in arsim and in BlueSky (headless): simulated aircraft-seconds per second.

arsim flies the ARS scenario (Ts = 90 s, 4 aircraft to the gap, 10 aircraft) with its
flyable aircraft and BADA 3; the scenario is exported with ``arsim export --format scn``
and replayed in BlueSky 1.1 (bluesky-simulator, headless, OpenAP performance, its default
0.05 s step) for the same simulated time. Both figures count airborne aircraft times
simulated seconds. BlueSky runs in its own process (it keeps global state).
Run: python benchmarks/bluesky_compare.py   (needs: pip install bluesky-simulator)
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from arsim.exports import load_run
from arsim.exports.bluesky import to_scn
from arsim.sim import Scenario, Simulation, write_outputs

BLUESKY = """
import sys, time
import bluesky as bs
from bluesky import stack
bs.init(mode="sim", detached=True)
stack.stack("IC " + sys.argv[1])
stack.stack("OP")
end = float(sys.argv[2])
ac_seconds, last, start = 0.0, 0.0, time.perf_counter()
while bs.sim.simt < end:
    bs.sim.step()
    ac_seconds += bs.traf.ntraf * (bs.sim.simt - last)
    last = bs.sim.simt
print(ac_seconds, time.perf_counter() - start, bs.sim.simdt)
"""


def main() -> None:
    scenario = Scenario(spacing_s=90.0, aircraft_to_gap=4, missed_approach="ars")
    start = time.perf_counter()
    result = Simulation(scenario).run()
    wall = time.perf_counter() - start
    steps = len(result.records)
    end = max(result.landed.values())
    print(f"arsim:   {steps:8,d} aircraft-s in {wall:6.2f} s = {steps / wall:10,.0f} aircraft-s/s")
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        write_outputs(result, run_dir)
        scn = Path(tmp) / "malaga.scn"
        scn.write_text(to_scn(load_run(run_dir)))
        env = {**os.environ, "HOME": tmp}
        out = subprocess.run(
            [sys.executable, "-c", BLUESKY, str(scn), str(end)],
            capture_output=True,
            text=True,
            env=env,
            cwd=tmp,
            check=False,
        )
        if out.returncode != 0:
            print("BlueSky did not run:", out.stderr.strip().splitlines()[-1:])
            return
        ac_s, bs_wall, dt = (float(v) for v in out.stdout.split()[-3:])
    print(
        f"BlueSky: {ac_s:8,.0f} aircraft-s in {bs_wall:6.2f} s = {ac_s / bs_wall:10,.0f} "
        f"aircraft-s/s (step {dt:g} s)"
    )
    print(f"ratio arsim / BlueSky: {(steps / wall) / (ac_s / bs_wall):.1f}")


if __name__ == "__main__":
    main()
