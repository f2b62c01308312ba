"""Bake a folder tree of clips into .wclip assets as Dask tasks, one task per
clip, incrementally (docs/pipeline.md#dask).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/bake_library.py IN_DIR OUT_DIR
        [--workers 2] [--scheduler tcp://HOST:8786] [--max-error 0.01] [--foot-ik] [--report report.csv]

Each clip is baked by wavanim.bake, as `wavanim bake` bakes it (the same
bytes), into the same relative path under OUT_DIR with the extension
.wclip. Beside each asset, ASSET.wclip.key holds the hash of the input's
bytes and the settings: a re-run skips every clip whose key still matches,
as a build system skips an up-to-date target. The asset is written through a
temporary file and renamed (by the bake), then the key (the same way): a
run killed at any point leaves assets that are complete or absent, and
never a key without its asset. The per-clip reports are gathered into one
CSV and one JSON.

Without --scheduler the bake runs on a LocalCluster of --workers processes
on this machine; with it, on that cluster (every worker needs the wavanim
module and the same paths, e.g. a shared file system).
"""
import argparse
import csv
import functools
import hashlib
import json
import os
import sys
import tempfile

import wavanim

CLIP_EXTENSIONS = (".bvh", ".amc", ".gltf", ".glb", ".fbx", ".dae", ".acl.sjson")


def find_clips(folder):
    """Every clip file under `folder`, sorted, as paths relative to it."""
    found = []
    for root, _, files in os.walk(folder):
        for name in files:
            if name.lower().endswith(CLIP_EXTENSIONS):
                found.append(os.path.relpath(os.path.join(root, name), folder))
    return sorted(found)


def settings_args(settings):
    """The bake's keyword options for wavanim.bake from the settings dict."""
    options = {"max_error": settings["max_error"]}
    if settings["foot_ik"]:
        options["foot_ik"] = True
    return options


def file_digest(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


@functools.lru_cache(maxsize=None)
def baker_digest():
    """The build of the baker (its module's bytes): a new wavanim may bake other bytes."""
    return file_digest(wavanim._wavanim.__file__)


def key_of(path, settings):
    """What decides the asset: the input's bytes, the settings and the baker's build."""
    return hashlib.sha256((file_digest(path) + json.dumps(settings, sort_keys=True) + baker_digest()).encode()).hexdigest()


def write_atomically(path, text):
    folder = os.path.dirname(path) or "."
    fd, temporary = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=".key")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.remove(temporary)
        raise


def bake_one(source, asset, settings):
    """One task: bake `source` into `asset` unless its key is up to date. Returns the report row."""
    key = key_of(source, settings)
    key_file = asset + ".key"
    if os.path.exists(asset) and os.path.exists(key_file):
        with open(key_file) as f:
            if f.read().strip() == key:
                return {"input": source, "output": asset, "status": "up to date"}
    os.makedirs(os.path.dirname(asset) or ".", exist_ok=True)
    try:
        report = wavanim.bake(source, asset, **settings_args(settings))
    except ValueError as e:  # wavanim.ImportError and bad options: reported, the other clips go on
        return {"input": source, "output": asset, "status": "error", "error": str(e)}
    write_atomically(key_file, key + "\n")
    return {"input": source, "output": asset, "status": "baked", "compressed_bytes": report["compressed_bytes"],
            "ratio": report["ratio"], "max_vv_error_cm": report["max_vv_error_cm"], "bake_ms": report["bake_ms"]}


def bake_library(in_dir, out_dir, settings, client):
    """Submits one task per clip to `client` and gathers the rows, in clip order."""
    clips = find_clips(in_dir)
    futures = []
    for relative in clips:
        stem = relative[: -len(".acl.sjson")] if relative.lower().endswith(".acl.sjson") else os.path.splitext(relative)[0]
        futures.append(client.submit(bake_one, os.path.join(in_dir, relative), os.path.join(out_dir, stem + ".wclip"), settings,
                                     key="bake-" + relative, pure=False))
    return client.gather(futures)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("in_dir")
    parser.add_argument("out_dir")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    parser.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://HOST:8786) instead of a LocalCluster")
    parser.add_argument("--max-error", type=float, default=0.01, help="max virtual-vertex error, cm (bake's default 0.01)")
    parser.add_argument("--foot-ik", action="store_true")
    parser.add_argument("--report", help="CSV of every clip (a .json beside it with the same rows)")
    args = parser.parse_args(argv)
    from dask.distributed import Client, LocalCluster

    settings = {"max_error": args.max_error, "foot_ik": args.foot_ik}
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        client = Client(LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None))
    with client:
        rows = bake_library(args.in_dir, args.out_dir, settings, client)
    counts = {}
    for row in rows:
        counts[row["status"]] = counts.get(row["status"], 0) + 1
    print(f"{len(rows)} clips: " + ", ".join(f"{n} {status}" for status, n in sorted(counts.items())))
    if args.report:
        columns = ["input", "output", "status", "compressed_bytes", "ratio", "max_vv_error_cm", "bake_ms", "error"]
        with open(args.report, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=columns)
            writer.writeheader()
            for row in rows:
                writer.writerow({c: row.get(c, "") for c in columns})
        with open(os.path.splitext(args.report)[0] + ".json", "w") as f:
            json.dump(rows, f, indent=1)
    return 1 if counts.get("error") else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
