#!/usr/bin/env python3
"""Re-measures the README's scenario figures: runs `afrlio run` for each (scenario, method, GPS
policy) the README quotes, two at a time, and prints one line of figures per run from its
metrics.json (APE / RPE of the final and the online estimate, GNSS recall and acceptance, radar
and LiDAR dynamic figures, switching delays). Compare its output with the README before quoting.

  tools/scripts/scenario_figures.py [--afrlio build/afrlio] [--out /tmp/afrlio-figures] [--jobs 2]
                                    [--only demo,tunnel_gnss]

Each run gets AFRLIO_THREADS=1 (the outputs do not depend on it). Exit 1 if any run failed.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys

# (scenario, method, gps): what the README's "Measured" section quotes from `afrlio run`.
RUNS = [
    ("demo", "afrlio", "adaptive"),
    ("smoke_field", "lio", "off"), ("smoke_field", "rio", "off"), ("smoke_field", "afrlio", "off"),
    ("tunnel_gnss", "afrlio", "off"), ("tunnel_gnss", "lrio", "off"), ("tunnel_gnss", "rio", "off"),
    ("tunnel_gnss", "lio", "off"),
    ("tunnel_gnss", "afrlio", "adaptive"), ("tunnel_gnss", "afrlio", "threshold"),
    ("tunnel_gnss", "afrlio", "constant"),
    ("tunnel_gnss_long", "afrlio", "adaptive"), ("tunnel_gnss_long", "afrlio", "threshold"),
    ("tunnel_gnss_long", "afrlio", "constant"), ("tunnel_gnss_long", "afrlio", "off"),
    ("campus_static", "afrlio", "adaptive"), ("highway_tunnel", "afrlio", "adaptive"),
    ("traffic", "afrlio", "adaptive"), ("mixed_dynamic", "afrlio", "adaptive"),
    ("indoor_outdoor", "afrlio", "adaptive"), ("crowd", "afrlio", "adaptive"),
    ("snowy_campus", "afrlio", "adaptive"),
]


def run(afrlio, root, out, scenario, method, gps):
    folder = os.path.join(out, f"{scenario}-{method}-{gps}")
    cmd = [afrlio, "run", os.path.join(root, "scenarios", scenario + ".yaml"), "--method", method,
           "--gps", gps, "--out", folder, "--no-render", "--quiet"]
    env = dict(os.environ, AFRLIO_THREADS="1")
    done = subprocess.run(cmd, env=env, capture_output=True, text=True)
    return folder, done.returncode, done.stderr.strip()


def fmt(value, digits=3):
    return "-" if value is None else f"{value:.{digits}f}"


def line(folder):
    m = json.load(open(os.path.join(folder, "metrics.json")))
    gps, radar, lidar = m.get("gps") or {}, m.get("radar") or {}, m.get("lidar") or {}
    online, deg = m.get("online") or {}, m.get("degradation") or {}
    return (f"{os.path.basename(folder):34s} APE {fmt(m.get('ape_rmse_m'), 4)} RPE {fmt(m.get('rpe_rmse_m'))}"
            f" online {fmt(online.get('ape_rmse_m'))} | GNSS recall {fmt(gps.get('outlier_recall'))}"
            f" acceptance {fmt(gps.get('inlier_acceptance'))} | radar precision {fmt(radar.get('dynamic_precision'))}"
            f" recall {fmt(radar.get('dynamic_recall'))} ego {fmt(radar.get('ego_velocity_rmse_mps'))}"
            f" | LiDAR removed {fmt(lidar.get('dynamic_removed_recall'))} | switch delay"
            f" {fmt(deg.get('detection_delay_s'), 2)} / {fmt(deg.get('recovery_delay_s'), 2)}"
            f" false {deg.get('false_switches', '-')}")


def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--afrlio", default=os.path.join(root, "build", "afrlio"))
    parser.add_argument("--out", default="/tmp/afrlio-figures")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--only", default="", help="comma-separated scenario names (default: all)")
    args = parser.parse_args()
    only = {name for name in args.only.split(",") if name}
    runs = [r for r in RUNS if not only or r[0] in only]
    unknown = only - {r[0] for r in RUNS}
    if unknown:
        parser.error(f"--only {args.only}: no figures quoted for {', '.join(sorted(unknown))}")
    if args.jobs < 1:
        parser.error(f"--jobs must be at least 1, got {args.jobs}")
    if not os.access(args.afrlio, os.X_OK):
        parser.error(f"--afrlio {args.afrlio}: not an executable (build first: cmake --build build)")
    os.makedirs(args.out, exist_ok=True)
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run, args.afrlio, root, args.out, *r) for r in runs]
        for f in futures:  # in the list's order
            folder, code, err = f.result()
            if code != 0:
                failed += 1
                print(f"{os.path.basename(folder):34s} FAILED (exit {code}): {err}")
            else:
                print(line(folder), flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
