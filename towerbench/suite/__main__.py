"""``python -m towerbench.suite make SPEC.yaml --out DIR [--seeds A-B]`` and ``... show DIR``.

``make`` turns a spec of variations into a suite folder (towerbench.suite); ``show`` checks a
folder against its manifest and lists its instances and the rejected ones with their reasons.
Exit 0 when done, 2 on a bad spec or a folder that does not match its manifest (nothing written).
"""

from __future__ import annotations

import argparse
import json
import sys

from towerbench.suite import SuiteError, load, make, parse_seeds, read_spec


def _show(manifest: dict, root, listing: bool = False) -> None:
    """The suite in one line and its rejected instances; with ``listing``, every instance, its seed and the
    variations that set it apart (those that differ between instances; all of them when none does)."""
    inst, rej = manifest["instances"], manifest["rejected"]
    print(f"suite {manifest['suite']}: {len(inst)} instances, {len(rej)} rejected, in {root} "
          f"(seeds {manifest['seeds'][0]}-{manifest['seeds'][-1]}, {manifest['generator']} "
          f"version {manifest['generator_version']})")
    if listing and inst:
        keys = list(inst[0]["variation"])
        varied = [k for k in keys if len({json.dumps(i["variation"].get(k)) for i in inst}) > 1] or keys
        width = max(len(i["name"]) for i in inst)
        for i in inst:
            print(f"  {i['name']:<{width}}  seed {i['seed']}  "
                  + ", ".join(f"{k}={i['variation'].get(k)}" for k in varied))
    for r in rej:
        print(f"  rejected {r['name']}: {r['reason']}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m towerbench.suite", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    mk = sub.add_parser("make", help="make a suite folder from a spec")
    mk.add_argument("spec", help="the spec YAML (conf/suite/ladder.yaml)")
    mk.add_argument("--out", required=True, help="the suite folder to write (new, or holding this suite)")
    mk.add_argument("--seeds", help="instance seeds, A-B or A,B,C (default: the spec's seeds)")
    sh = sub.add_parser("show", help="check a suite folder against its manifest and list it")
    sh.add_argument("folder")
    args = ap.parse_args(argv)
    try:
        if args.cmd == "make":
            spec = read_spec(args.spec)
            seeds = parse_seeds(args.seeds, "--seeds") if args.seeds is not None else None
            manifest = make(spec, args.out, seeds, progress=lambda k, n, name: print(
                f"  [{k + 1}/{n}] {name}", file=sys.stderr, flush=True) if n > 20 and k % 10 == 0 else None)
            _show(manifest, args.out)
            print(f"run it: towerbench -m suite={args.out} method=stl,rrtstar")
        else:
            _show(load(args.folder).manifest, args.folder, listing=True)
    except SuiteError as e:
        print(f"towerbench.suite: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
