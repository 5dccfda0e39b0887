"""A fleet's drives on a Dask cluster: what `navigator batch` does on one machine, spread over
the workers of a scheduler (Debian: python3-distributed).

    python3 -m navigator.fleet --scheduler local --workers 2 --map M.gpkg --drives DIR --out OUT
    python3 -m navigator.fleet --scheduler tcp://10.0.0.5:8786 --map M.gpkg --drives DIR --out OUT

Each worker process loads the map once (on its first drive, kept for every later one) and runs
drives with the library's own batch code (nav_batch_drive), so that OUT holds exactly what
`navigator batch` writes: OUT/<stem>/ per drive and OUT/summary.csv, summary.json. The map, the
drives and OUT are read and written by path: on a cluster they must be at the same paths on every
worker and on the client (a shared filesystem), and libnavigator.so and this package installed
on every worker. Exit status: 0 every drive succeeded, 1 any failed, 2 bad usage.
"""
import argparse
import importlib
import json
import os
import sys
import threading
import time

import navigator

_maps = {}
_maps_lock = threading.Lock()


def _worker_map(map_path):
    """This worker process's copy of the map, loaded on first use."""
    with _maps_lock:
        m = _maps.get(map_path)
        if m is None:
            m = _maps[map_path] = navigator.Map(map_path)
        return m


def run_drive(map_path, drive_path, out_dir, config_path=None):
    """One drive on a worker (the task the client submits): its summary entry, plus the
    worker's map load time."""
    m = _worker_map(map_path)
    entry = m.process(drive_path, out_dir, config_path)
    return entry, m.load_s


def warm_up(map_path):
    """Loads the map on a worker before any drive; returns its load time, seconds."""
    return _worker_map(map_path).load_s


def _arguments(argv):
    p = argparse.ArgumentParser(
        prog="python3 -m navigator.fleet",
        description="Runs every drive log (.csv, .csv.gz) and GPS trace (.gpx, .nmea) of a "
                    "folder or list on a Dask cluster, as `navigator batch` does on one machine.")
    p.add_argument("--scheduler", required=True,
                   help="a scheduler's address (tcp://HOST:8786), or 'local' for a cluster of "
                        "--workers processes on this machine (loopback)")
    p.add_argument("--map", required=True, help="road map made by navigator import")
    p.add_argument("--drives", required=True, help="a folder of drives, or a list of paths")
    p.add_argument("--out", required=True, help="one folder per drive and the summary")
    p.add_argument("--workers", type=int, default=2,
                   help="worker processes of the local cluster (default 2)")
    p.add_argument("--config", help="engine settings for every drive log (as run --config)")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress")
    a = p.parse_args(argv)
    if a.workers < 1:
        p.error("--workers must be at least 1")
    return a


def _need_distributed():
    """Dask's `distributed`, or exit 2 saying which interpreter lacks it and how to get it."""
    try:
        import distributed  # noqa: F401  (imported here: --help needs no Dask)
    except ImportError:
        print("navigator.fleet: this Python (%s, %d.%d) has no module 'distributed' (Dask): "
              "install python3-distributed (Debian; for /usr/bin/python3) or run `%s -m pip "
              "install distributed`, or run the fleet with /usr/bin/python3"
              % (sys.executable, sys.version_info[0], sys.version_info[1], sys.executable),
              file=sys.stderr)
        sys.exit(2)


def _client(args):
    from distributed import Client, LocalCluster
    if args.scheduler == "local":
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None)
        return Client(cluster), cluster
    return Client(args.scheduler), None


def main(argv=None):
    args = _arguments(sys.argv[1:] if argv is None else argv)
    try:
        drives = navigator.list_drives(args.drives)
    except navigator.NavigatorError as e:
        print("navigator.fleet: %s" % e, file=sys.stderr)
        return 2
    if not os.path.isfile(args.map):
        print("navigator.fleet: %s: no such map" % args.map, file=sys.stderr)
        return 2
    _need_distributed()
    os.makedirs(args.out, exist_ok=True)
    # The tasks by reference to this module as workers import it (run as __main__, its
    # functions would be pickled by value, with their lock).
    tasks = importlib.import_module("navigator.fleet")
    client, cluster = _client(args)
    try:
        start = time.monotonic()
        workers = len(client.scheduler_info()["workers"])
        loads = client.run(tasks.warm_up, os.path.abspath(args.map))  # the map once per worker
        futures = [client.submit(tasks.run_drive, os.path.abspath(args.map), d["path"], args.out,
                                 args.config, key="drive-%d-%s" % (i, d["stem"]), pure=False)
                   for i, d in enumerate(drives)]
        entries = []
        for i, f in enumerate(futures):
            entry, _ = f.result()
            entry["drive"] = drives[i]["path"]  # as listed (the library saw the same path)
            entries.append(entry)
            if not args.quiet:
                print("navigator.fleet: [%d/%d] %s: %s (%.2f s)"
                      % (i + 1, len(drives), entry["drive"],
                         "ok" if entry["status"] == "ok" else entry.get("error", "failed"),
                         entry["seconds"]), file=sys.stderr)
        wall_s = time.monotonic() - start
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    summary = navigator.finish_batch(args.map, args.drives, args.out, max(workers, 1),
                                     max(loads.values()) if loads else 0.0, wall_s, entries)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print("navigator.fleet: %d drives on %s with %d workers: %d ok, %d failed in %.2f s"
              % (len(drives), args.map, workers, summary["succeeded"], summary["failed"],
                 wall_s))
        print("summary: %s/summary.csv" % args.out)
    return 1 if summary["failed"] > 0 else 0


if __name__ == "__main__":
    sys.exit(main())
