"""A synthetic fleet for bench/fleet/run.sh: <out>/rig-NNN/run-MM/identify.json, each a copy of
one identify result with every free parameter moved by a seeded N(0, sigma) draw, and rig-007's
first parameter moving by 1 sigma per run (a drift)."""
import json
import os
import random
import sys

seed_path, out, rigs, runs = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
seed = json.load(open(seed_path))
rng = random.Random(1)
for r in range(rigs):
    for k in range(runs):
        doc = json.loads(json.dumps(seed))
        for i, (name, p) in enumerate(sorted(doc["parameters"].items())):
            if p.get("fixed") or p.get("std_error") is None:
                continue
            p["value"] += rng.gauss(0.0, p["std_error"])
            if r == 7 and i == 0:
                p["value"] += k * p["std_error"]
        folder = os.path.join(out, "rig-%03d" % r, "run-%02d" % k)
        os.makedirs(folder, exist_ok=True)
        json.dump(doc, open(os.path.join(folder, "identify.json"), "w"))
