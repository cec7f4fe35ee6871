"""Kill a short run with SIGKILL at N random moments, resume each to the end, and count
how many final state digests equal the uninterrupted run's (all must).

    python scripts/kill_resume.py [--n 20]
"""

import argparse
import json
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CASE = ["cases/laminar-d010.toml", "--set", "numerics.dx=0.0125", "--set", "flume.length=1.0",
        "--set", "run.t_end=0.6", "--set", "output.interval=0.2", "--set",
        "output.checkpoint_interval=0.1", "--set", "output.average_window=0.3", "--quiet"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    cli = [sys.executable, "-m", "sphflume.cli"]
    with tempfile.TemporaryDirectory() as tmp:
        ref = Path(tmp) / "ref"
        t0 = time.time()
        subprocess.run([*cli, "run", *CASE, "--out", str(ref)], check=True,
                       stderr=subprocess.DEVNULL)
        wall = time.time() - t0
        digest = json.loads((ref / "summary.json").read_text())["state_digest"]
        same = 0
        for i in range(a.n):
            d = Path(tmp) / f"k{i}"
            p = subprocess.Popen([*cli, "run", *CASE, "--out", str(d)],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            delay = rng.uniform(0.1, 0.95) * wall
            time.sleep(delay)
            p.send_signal(signal.SIGKILL)
            p.wait()
            if not (d / "checkpoint.npz").exists():
                print(f"kill {i}: at {delay:.1f} s, before the first checkpoint; rerun")
                subprocess.run([*cli, "run", *CASE, "--out", str(d), "--force"], check=True,
                               stderr=subprocess.DEVNULL)
            else:
                subprocess.run([*cli, "resume", str(d), "--quiet"], check=True,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            s = json.loads((d / "summary.json").read_text())
            ok = s["state_digest"] == digest
            same += ok
            print(f"kill {i}: at {delay:.1f} s of {wall:.1f} s, resumed {s.get('resumed', 0)}x, "
                  f"digest {'equal' if ok else 'DIFFERENT'}", flush=True)
        print(f"kills={a.n} digests_equal={same}")
        return 0 if same == a.n else 1


if __name__ == "__main__":
    sys.exit(main())
