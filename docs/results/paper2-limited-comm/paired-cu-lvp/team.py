#!/usr/bin/env python3
"""Per-row team measures from a `sweep --preset paper2 --methods cu_new` runs.csv (stdlib only).

    python3 team.py DIR/runs.csv [DIR2/runs.csv] [--table data/reference/paper2-limited-comm.csv]

For each (size, p, agents) row with 2+ robots, the decentralized condition (fault column
with a range) against the p2 model's CU-LVP (fault `p2`) on the same run index:
rounds paired difference +- SE and verdict (|z| > 1.96), all-know mean / union mean and
the share of runs where every robot knew the map, runs whose union did not end `explored`
(a deadlock leaves a reachable cell unknown; runs.csv has no unknown count, so every
non-explored run is counted; a run where the union is complete but some robot's map is not
shows in the all-know share instead), cells ratio (comm_cells / comm_cost) and bytes
per receiver ratio (radio_rx_bytes / comm_bytes_2bit), ratios of the row means.
With a second file: the paired rounds difference of file 1's radio runs minus file 2's.
With --table: ours against the paper's CU-LVP table (new_cu_diffgoal_path_0.2), unpaired:
our mean - the table's mean +- both standard errors combined, verdict at |z| > 1.96.
"""
import csv, math, sys
from collections import defaultdict

def load(path):
    rows = defaultdict(dict)  # (size,p,agents) -> cond -> run -> row
    with open(path) as f:
        for r in csv.DictReader(f):
            if r["method"] != "cu_new":
                continue
            fault = r.get("fault", "")
            cond = "p2" if "p2" in fault else ("radio" if fault not in ("", "none") else "team")
            key = (int(r["size"]), float(r["obstacle_prob"]), int(r["agents"]))
            rows[key].setdefault(cond, {})[int(r["run"])] = r
    return rows

def paired(a, b):
    d = [x - y for x, y in zip(a, b)]
    n = len(d)
    m = sum(d) / n
    if n < 2:
        return m, 0.0, 0.0, n
    sd = math.sqrt(sum((x - m) ** 2 for x in d) / (n - 1))
    se = sd / math.sqrt(n)
    return m, se, (m / se if se > 0 else 0.0), n

def verdict(m, se):
    if se == 0:
        return "tie" if m == 0 else ("better" if m < 0 else "worse")
    z = m / se
    return "better" if z < -1.96 else ("worse" if z > 1.96 else "tie")

def fnum(x):
    return float(x) if x not in ("", None) else None

def table(path):
    t = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            if r["method"] == "new_cu_diffgoal_path_0.2":
                size = int(r["size"].split("x")[0])
                size = 31 if size == 30 else size
                t[(size, float(r["obstacle_prob"]), int(r["agents"]))] = (
                    float(r["rounds_mean"]), float(r["rounds_std"]) / math.sqrt(float(r["runs"])))
    return t

def main():
    args = sys.argv[1:]
    tab = None
    if "--table" in args:
        i = args.index("--table")
        tab = table(args[i + 1])
        del args[i:i + 2]
    a = load(args[0])
    b = load(args[1]) if len(args) > 1 else None
    tally = defaultdict(int)
    dead_total = 0
    print("| size | p | agents | n | rounds − CU-LVP | verdict | all know / union | all know share | deadlocked | cells / CU-LVP | bytes per receiver / CU-LVP 2-bit |" + (" vs file 2 |" if b else "") + (" vs the paper's table |" if tab else ""))
    print("|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|" + ("---:|" if b else "") + ("---:|" if tab else ""))
    for key in sorted(a, key=lambda k: (k[0], -k[1], k[2])):
        size, p, agents = key
        c = a[key]
        if "radio" not in c:
            continue
        radio = c["radio"]
        dead = sum(1 for r in radio.values() if r["stopped"] != "explored")
        dead_total += dead
        if agents < 2 or "p2" not in c:
            continue
        p2 = c["p2"]
        runs = sorted(set(radio) & set(p2))
        m, se, z, n = paired([float(radio[i]["rounds"]) for i in runs], [float(p2[i]["rounds"]) for i in runs])
        v = verdict(m, se)
        tally[v] += 1
        know = [fnum(radio[i]["rounds_all_know"]) for i in runs]
        kn = [k for k in know if k is not None]
        union = sum(float(radio[i]["rounds"]) for i in runs) / n
        ratio = (sum(kn) / len(kn)) / union if kn else float("nan")
        share = len(kn) / n
        cells = sum(float(radio[i]["comm_cells"]) for i in runs) / max(1.0, sum(float(p2[i]["comm_cost"] or 0) for i in runs))
        rx = sum(float(radio[i]["radio_rx_bytes"] or 0) for i in runs) / max(1.0, sum(float(p2[i]["comm_bytes_2bit"] or 0) for i in runs))
        extra = ""
        if b is not None and key in b and "radio" in b[key]:
            rb = b[key]["radio"]
            rr = sorted(set(radio) & set(rb))
            m2, se2, z2, n2 = paired([float(radio[i]["rounds"]) for i in rr], [float(rb[i]["rounds"]) for i in rr])
            v2 = verdict(m2, se2)
            tally["vs2_" + v2] += 1
            extra = f" {m2:+.2f} ± {se2:.2f} {v2} |"
        if tab is not None and key in tab:
            rr = [float(radio[i]["rounds"]) for i in runs]
            mean = sum(rr) / n
            se_o = math.sqrt(sum((x - mean) ** 2 for x in rr) / (n - 1) / n)
            tm, tse = tab[key]
            dse = math.sqrt(se_o ** 2 + tse ** 2)
            vt = verdict(mean - tm, dse)
            tally["table_" + vt] += 1
            extra += f" {mean:.2f} vs {tm:.2f}: {mean - tm:+.2f} ± {dse:.2f} {vt} |"
        print(f"| {size}x{size} | {p} | {agents} | {n} | {m:+.2f} ± {se:.2f} (z {z:+.1f}) | {v} | {ratio:.2f} | {100*share:.1f}% | {dead} | {cells:.4f} | {rx:.4f} |{extra}")
    print()
    print(f"rounds vs CU-LVP: {tally['better']} better / {tally['tie']} tie / {tally['worse']} worse; runs not ending explored (all rows, incl. 1 robot): {dead_total}")
    if tab:
        print(f"against the paper's table (unpaired): {tally['table_better']} better / {tally['table_tie']} tie / {tally['table_worse']} worse")
    if b:
        print(f"file 1 vs file 2 rounds: {tally['vs2_better']} better / {tally['vs2_tie']} tie / {tally['vs2_worse']} worse")

main()
