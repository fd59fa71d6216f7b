#!/usr/bin/env python3
"""Helpers of bench/mrpt/run.sh (standard library only).

Subcommands:
  gt-tum GT.txt OUT.tum           MRPT's `t x y phi` ground truth -> TUM
  map-info MAP.yaml               shell variables: image, resolution, bounds
  first-pose GT.txt [--stamps F]  ground-truth pose at the first stamp
  ini TEMPLATE OUT key=value ...  copy an MRPT ini, overriding keys of its
                                  [LocalizationExperiment] section
  score-ours  ...                 score one locstudio-batch run  -> JSON
  score-mrpt  ...                 score one pf-localization run  -> JSON
  table RESULTS_DIR OUT.md        aggregate the per-run JSON files

Convergence: the first pose from which the position error stays below
--pos-tol (0.3 m) and the heading error below --yaw-tol (10 deg) up to the
end of the log. A run succeeds when it converges; its RMSE is the position
RMSE from that pose on.
"""
import argparse
import json
import math
import os
import re
import statistics
import sys


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def read_gt(path):
    """MRPT ground truth: one `t x y phi` row per scan (phi in rad)."""
    rows = []
    with open(path) as f:
        for line in f:
            v = line.split()
            if len(v) >= 4 and not line.startswith(("#", "%")):
                rows.append(tuple(float(x) for x in v[:4]))
    return rows


def read_time(path):
    """/usr/bin/time -f '%U %S %e' output: (user+sys CPU, wall)."""
    with open(path) as f:
        for line in f:
            v = line.split()
            if len(v) == 3:
                try:
                    u, s, e = (float(x) for x in v)
                    return u + s, e
                except ValueError:
                    pass
    return float("nan"), float("nan")


def convergence(pos_err, yaw_err, pos_tol, yaw_tol):
    """Index from which all errors are within tolerance, or None."""
    idx = None
    for i in range(len(pos_err) - 1, -1, -1):
        if pos_err[i] < pos_tol and abs(yaw_err[i]) < yaw_tol:
            idx = i
        else:
            break
    return idx


def summarize(pos_err, yaw_err, args):
    yaw_tol = math.radians(args.yaw_tol)
    i = convergence(pos_err, yaw_err, args.pos_tol, yaw_tol)
    out = {"poses": len(pos_err), "converged": i is not None}
    if i is not None:
        tail = pos_err[i:]
        out["converged_at"] = i
        out["rmse_m"] = math.sqrt(sum(e * e for e in tail) / len(tail))
        out["yaw_rmse_deg"] = math.degrees(
            math.sqrt(sum(e * e for e in yaw_err[i:]) / len(tail)))
    if pos_err:
        out["rmse_all_m"] = math.sqrt(sum(e * e for e in pos_err) / len(pos_err))
    return out


def cmd_gt_tum(a):
    with open(a.out, "w") as f:
        f.write("# timestamp tx ty tz qx qy qz qw\n")
        for t, x, y, phi in read_gt(a.gt):
            f.write("%.6f %.6f %.6f 0 0 0 %.9f %.9f\n"
                    % (t, x, y, math.sin(phi / 2), math.cos(phi / 2)))


def read_pgm_size(path):
    """Width and height from a binary or ASCII PGM header."""
    with open(path, "rb") as f:
        data = f.read(4096)
    tokens, i = [], 0
    while len(tokens) < 3 and i < len(data):
        if data[i:i + 1] == b"#":
            while i < len(data) and data[i:i + 1] != b"\n":
                i += 1
        elif data[i:i + 1].isspace():
            i += 1
        else:
            j = i
            while j < len(data) and not data[j:j + 1].isspace():
                j += 1
            tokens.append(data[i:j].decode())
            i = j
    return int(tokens[1]), int(tokens[2])


def cmd_map_info(a):
    """Shell assignments for a map_server YAML: image, resolution, origin
    pixel (image2gridmap's --px/--py, counted from the lower-left corner)
    and the map's bounds."""
    vals = {}
    with open(a.yaml) as f:
        for line in f:
            line = line.split("#", 1)[0]
            if ":" in line:
                k, v = line.split(":", 1)
                vals[k.strip()] = v.strip()
    image = vals["image"]
    if not os.path.isabs(image):
        image = os.path.join(os.path.dirname(os.path.abspath(a.yaml)), image)
    res = float(vals["resolution"])
    ox, oy = (float(x) for x in vals["origin"].strip("[]").split(",")[:2])
    w, h = read_pgm_size(image)
    print("MAP_IMAGE=%s" % image)
    print("MAP_RES=%.10g" % res)
    print("MAP_PX=%.4f" % (-ox / res))
    print("MAP_PY=%.4f" % (-oy / res))
    print("MAP_XMIN=%.6f MAP_XMAX=%.6f" % (ox, ox + w * res))
    print("MAP_YMIN=%.6f MAP_YMAX=%.6f" % (oy, oy + h * res))


def cmd_first_pose(a):
    """Ground-truth pose at a stamp (the first line of a stamps file, or
    the first ground-truth row): `x y yaw_rad yaw_deg`."""
    gt = read_gt(a.gt)
    row = gt[0]
    if a.stamps:
        with open(a.stamps) as f:
            t = float(f.readline().split()[0])
        row = min(gt, key=lambda r: abs(r[0] - t))
    print("%.6f %.6f %.9f %.6f" % (row[1], row[2], row[3], math.degrees(row[3])))


def cmd_ini(a):
    over = dict(kv.split("=", 1) for kv in a.set)
    out, sect, seen = [], None, set()

    def flush():
        for k, v in over.items():
            if k not in seen:
                out.append("%s=%s" % (k, v))
                seen.add(k)

    with open(a.template) as f:
        for line in f.read().splitlines():
            m = re.match(r"\s*\[(\w+)\]", line)
            if m:
                if sect == "LocalizationExperiment":
                    flush()
                sect = m.group(1)
            m = re.match(r"\s*([A-Za-z_0-9]+)\s*=", line)
            if sect == "LocalizationExperiment" and m and m.group(1) in over:
                out.append("%s=%s" % (m.group(1), over[m.group(1)]))
                seen.add(m.group(1))
                continue
            out.append(line)
    if sect == "LocalizationExperiment":
        flush()
    with open(a.out, "w") as f:
        f.write("\n".join(out) + "\n")


def cmd_score_ours(a):
    gt = read_gt(a.gt)
    by_stamp = {round(r[0], 6): r for r in gt}
    pos_err, yaw_err = [], []
    missing = 0
    with open(a.traj) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = [float(x) for x in line.split()]
            g = by_stamp.get(round(v[0], 6))
            if g is None:
                missing += 1
                continue
            yaw = 2.0 * math.atan2(v[6], v[7])
            pos_err.append(math.hypot(v[1] - g[1], v[2] - g[2]))
            yaw_err.append(wrap(yaw - g[3]))
    out = summarize(pos_err, yaw_err, a)
    out["unmatched_poses"] = missing
    if a.ate and os.path.exists(a.ate):
        with open(a.ate) as f:
            out["evaluate_ate_rmse_m"] = json.load(f)["ate"]["rmse_m"]
    with open(a.run) as f:
        run = json.load(f)["timings"]
    cpu, wall = read_time(a.time)
    out.update({
        "tool": "locstudio", "updates": run["updates"],
        "filter_cpu_s": run["cpu_s"], "process_cpu_s": cpu, "wall_s": wall,
        "cpu_per_update_ms": 1e3 * run["cpu_s"] / max(1, run["updates"]),
        "total_cpu_per_update_ms": 1e3 * cpu / max(1, run["updates"]),
        "update_median_ms": run["update_median_ms"],
    })
    parts = []
    with open(a.diag) as f:
        header = f.readline().strip().split(",")
        col = header.index("particles")
        for line in f:
            v = line.strip().split(",")
            if len(v) > col and v[col]:
                parts.append(float(v[col]))
    if parts:
        out["particles_median"] = statistics.median(parts)
        out["particles_max"] = max(parts)
    with open(a.out, "w") as f:
        json.dump(out, f, indent=1)


POSE = r"\(([-\d.eE+]+),([-\d.eE+]+),([-\d.eE+]+)deg\)"


def cmd_score_mrpt(a):
    est, particles = [], []
    with open(a.stdout, errors="replace") as f:
        for line in f:
            m = re.search(r"PDF estimation: " + POSE, line)
            if m:
                est.append(tuple(float(x) for x in m.groups()))
                continue
            m = re.search(r"Executing ParticleFilter on (\d+) particles", line)
            if m:
                particles.append(int(m.group(1)))
    # Step k of pf-localization processes the k-th sensory frame of the
    # rawlog (step 0 only reports the initial PDF), so its stamp is the k-th
    # line of `rawlog-edit --list-timestamps`. pf-localization's own ground
    # truth lookup (printed as "Ground truth:") interpolates with a 200 ms
    # limit and prints (0,0,0) across the log's longer gaps; use the stamps.
    stamps = []
    with open(a.stamps) as f:
        for line in f:
            v = line.split()
            if v:
                stamps.append(float(v[0]))
    by_stamp = {round(r[0], 6): r for r in read_gt(a.gt)}
    pos_err, yaw_err, missing = [], [], 0
    for k, e in enumerate(est):
        g = by_stamp.get(round(stamps[k], 6)) if k < len(stamps) else None
        if g is None:
            missing += 1
            continue
        pos_err.append(math.hypot(e[0] - g[1], e[1] - g[2]))
        yaw_err.append(wrap(math.radians(e[2]) - g[3]))
    out = summarize(pos_err, yaw_err, a)
    out["unmatched_poses"] = missing
    steps = []
    if os.path.exists(a.exec_times):
        with open(a.exec_times) as f:
            steps = [float(x) for x in f.read().split()]
    cpu, wall = read_time(a.time)
    updates = len(steps) or len(particles)
    filter_cpu = cpu - a.startup_cpu
    out.update({
        "tool": "mrpt", "updates": updates,
        "filter_cpu_s": filter_cpu, "process_cpu_s": cpu, "wall_s": wall,
        "cpu_per_update_ms": 1e3 * filter_cpu / max(1, updates),
        "total_cpu_per_update_ms": 1e3 * cpu / max(1, updates),
        "update_median_ms": 1e3 * statistics.median(steps) if steps else float("nan"),
        "startup_cpu_s": a.startup_cpu,
    })
    if particles:
        out["particles_median"] = statistics.median(particles)
        out["particles_max"] = max(particles)
    with open(a.out, "w") as f:
        json.dump(out, f, indent=1)


def med(vals):
    vals = [v for v in vals if v is not None and not math.isnan(v)]
    return statistics.median(vals) if vals else float("nan")


def fmt(v, spec):
    return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def cmd_table(a):
    groups = {}
    for name in sorted(os.listdir(a.results)):
        if not name.endswith(".json"):
            continue
        # DATASET__MODE__TOOL__RUN.json
        parts = name[:-5].split("__")
        if len(parts) != 4:
            continue
        with open(os.path.join(a.results, name)) as f:
            groups.setdefault(tuple(parts[:3]), []).append(json.load(f))
    rows, agg = [], {}
    for (ds, mode, tool), runs in sorted(groups.items()):
        ok = [r for r in runs if r.get("converged")]
        g = {
            "success": len(ok), "runs": len(runs),
            "rmse": med([r["rmse_m"] for r in ok]),
            "yaw": med([r["yaw_rmse_deg"] for r in ok]),
            "rmse_all": med([r.get("rmse_all_m") for r in runs]),
            "conv": med([r["converged_at"] for r in ok]),
            "cpu_upd": med([r["cpu_per_update_ms"] for r in runs]),
            "tot_upd": med([r["total_cpu_per_update_ms"] for r in runs]),
            "upd_med": med([r["update_median_ms"] for r in runs]),
            "cpu": med([r["process_cpu_s"] for r in runs]),
            "updates": med([r["updates"] for r in runs]),
            "parts": med([r.get("particles_median") for r in runs]),
        }
        agg[(ds, mode, tool)] = g
    lines = [
        "| data | mode | tool | success | RMSE after conv. [m] | yaw RMSE [deg] | RMSE all poses [m] | converged at update "
        "| CPU/update, filter [ms] | CPU/update, whole process [ms] | median update wall [ms] "
        "| total CPU [s] | updates | median particles | CPU/update ours/MRPT | RMSE ours/MRPT |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for (ds, mode, tool), g in sorted(agg.items()):
        ratio_cpu = ratio_rmse = "—"
        ref = agg.get((ds, mode, "mrpt"))
        if tool != "mrpt" and ref:
            if ref["cpu_upd"] and not math.isnan(ref["cpu_upd"]):
                ratio_cpu = fmt(g["cpu_upd"] / ref["cpu_upd"], ".3f") + " (1/" + fmt(
                    ref["cpu_upd"] / g["cpu_upd"], ".1f") + ")"
            if not math.isnan(ref["rmse"]) and not math.isnan(g["rmse"]):
                ratio_rmse = fmt(g["rmse"] / ref["rmse"], ".2f")
        lines.append(
            "| %s | %s | %s | %d/%d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                ds, mode, tool, g["success"], g["runs"], fmt(g["rmse"], ".3f"),
                fmt(g["yaw"], ".2f"), fmt(g["rmse_all"], ".3f"), fmt(g["conv"], ".0f"), fmt(g["cpu_upd"], ".3f"),
                fmt(g["tot_upd"], ".3f"), fmt(g["upd_med"], ".3f"), fmt(g["cpu"], ".2f"),
                fmt(g["updates"], ".0f"), fmt(g["parts"], ".0f"), ratio_cpu, ratio_rmse))
    text = "\n".join(lines) + "\n"
    with open(a.out, "w") as f:
        f.write(text)
    sys.stdout.write(text)


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("gt-tum")
    s.add_argument("gt")
    s.add_argument("out")
    s.set_defaults(fn=cmd_gt_tum)
    s = sub.add_parser("map-info")
    s.add_argument("yaml")
    s.set_defaults(fn=cmd_map_info)
    s = sub.add_parser("first-pose")
    s.add_argument("gt")
    s.add_argument("--stamps")
    s.set_defaults(fn=cmd_first_pose)
    s = sub.add_parser("ini")
    s.add_argument("template")
    s.add_argument("out")
    s.add_argument("set", nargs="*")
    s.set_defaults(fn=cmd_ini)
    for name, fn in (("score-ours", cmd_score_ours), ("score-mrpt", cmd_score_mrpt)):
        s = sub.add_parser(name)
        s.add_argument("--gt", required=True)
        s.add_argument("--time", required=True)
        s.add_argument("--out", required=True)
        s.add_argument("--pos-tol", type=float, default=0.3)
        s.add_argument("--yaw-tol", type=float, default=10.0)
        if name == "score-ours":
            s.add_argument("--traj", required=True)
            s.add_argument("--run", required=True)
            s.add_argument("--diag", required=True)
            s.add_argument("--ate", help="metrics.json of `locstudio-batch evaluate --align none`")
        else:
            s.add_argument("--stdout", required=True)
            s.add_argument("--exec-times", required=True)
            s.add_argument("--stamps", required=True, help="rawlog-edit --list-timestamps output")
            s.add_argument("--startup-cpu", type=float, default=0.0)
        s.set_defaults(fn=fn)
    s = sub.add_parser("table")
    s.add_argument("results")
    s.add_argument("out")
    s.set_defaults(fn=cmd_table)
    a = p.parse_args()
    a.fn(a)


if __name__ == "__main__":
    main()
