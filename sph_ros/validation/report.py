"""The validation report: results.json, report.md and the PNG plots (error against wall time on
log-log axes per case with every profile on it, and each profile's finest run against the reference),
and the table of the cheapest configuration within 5, 10 and 20 % of the reference."""
import json
import math

from . import metrics as mt

THRESHOLDS = (0.05, 0.10, 0.20)
STYLE = {"seed": ("o", "--"), "modern": ("s", "-")}  # marker, line per profile


def _profiles(rows):
    """The profiles in the rows, in the order they were run."""
    return list(dict.fromkeys(r["profile"] for r in rows))


def _fmt(v, digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    return str(v)


def summarise(cases, rows):
    """Per case and profile: the observed convergence order of every metric (error ~ dx^p)."""
    out = {}
    for case in cases:
        out[case.name] = {}
        for prof in _profiles(rows):
            mine = [r for r in rows if r["case"] == case.name and r["profile"] == prof]
            out[case.name][prof] = {m: mt.convergence_order([r["dx"] for r in mine],
                                                            [r["errors"].get(m) for r in mine])
                                    for m in case.metrics}
    return out


def cheapest(case, rows, threshold):
    """The stable run of the case with the least wall time whose headline error is within threshold,
    or None."""
    head = next(iter(case.metrics))
    ok = [r for r in rows if r["case"] == case.name and r["status"] == "stable"
          and _finite(r["errors"].get(head)) and r["errors"][head] <= threshold and _finite(r["wall_time_s"])]
    return min(ok, key=lambda r: r["wall_time_s"]) if ok else None


def _finite(v):
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)


def write_json(path, cases, rows, orders, meta):
    doc = {"meta": meta,
           "cases": {c.name: {"title": c.title, "scene": str(c.scene), "reference": c.reference, "metrics": c.metrics,
                              "seed": c.seed, "convergence_order": orders[c.name],
                              "runs": [r for r in rows if r["case"] == c.name]} for c in cases}}
    path.write_text(json.dumps(doc, indent=2, default=float, allow_nan=True))


def _count(n):
    """A particle count for the tables; blank where the run never started (None)."""
    return "" if n is None else str(n)


def write_markdown(path, cases, rows, orders, meta, plots):
    lines = ["# Validation report", "",
             f"`{meta['command']}` — {meta['mode']} resolutions, profiles {', '.join(meta['profiles'])}, "
             f"{meta['threads']} Numba thread(s) per run, runs one after another; started {meta['started']}, "
             f"{meta['total_wall_s']:.0f} s in all.", "",
             "Wall time is the run's elapsed time after its first step (which includes Numba's compile or cache "
             "load), measurements included; particle-steps/s is the solver's alone. Errors are relative "
             "(dimensionless) unless the metric's name gives a unit. The observed order p fits error ~ dx^p "
             "over the resolutions run (negative: the error grows as dx shrinks). \"past a face\": fluid particles "
             "the guard found past a wall, structure or piston face during the run (a stable run may have some: "
             "see docs/stability.md); \"lost\": fluid particles that left the domain and were removed.", "",
             "## The cheapest configuration within 5, 10 and 20 %", "",
             "Per case, the stable run with the least wall time whose headline error (the case's first metric) is "
             "within the threshold: profile, resolution and wall time.", "",
             "| case | headline metric | " + " | ".join(f"<= {t:.0%}" for t in THRESHOLDS) + " |",
             "|---|---|" + "---|" * len(THRESHOLDS)]
    for case in cases:
        cells = []
        for t in THRESHOLDS:
            r = cheapest(case, rows, t)
            err = _fmt(r["errors"][next(iter(case.metrics))]) if r else ""
            cells.append(f"{r['profile']}, {r['label']}, {r['wall_time_s']:.3g} s ({err})" if r else "none")
        lines.append(f"| {case.name} | `{next(iter(case.metrics))}` | " + " | ".join(cells) + " |")
    lines.append("")
    for case in cases:
        mine = [r for r in rows if r["case"] == case.name]
        lines += [f"## {case.name}: {case.title}", "", f"Scene: `{case.scene.name}`. Reference: {case.reference}.", ""]
        if case.seed:
            lines += [f"The seed reports: {case.seed}.", ""]
        lines += ["Metrics:", ""] + [f"- `{m}`: {d}" for m, d in case.metrics.items()] + [""]
        head = ["profile", "resolution", "particles", "steps", "wall s", "particle-steps/s", "status", "past a face",
                "lost"]
        head += list(case.metrics)
        lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for r in mine:
            cells = [r["profile"], r["label"], str(r["particles"]), str(r["steps"]), _fmt(r["wall_time_s"]),
                     _fmt(r["particle_steps_per_s"]), r["status"], _count(r.get("penetrations")),
                     _count(r.get("lost"))] + [_fmt(r["errors"].get(m)) for m in case.metrics]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
        for prof, order in orders[case.name].items():
            lines.append(f"Observed order p, {prof}: " + ", ".join(f"`{m}` {_fmt(p, 2)}" for m, p in order.items())
                         + "  ")
        lines.append("")
        for prof in _profiles(mine):
            vals = [(r["label"], r["values"]) for r in mine if r["values"] and r["profile"] == prof]
            if vals:
                label, v = vals[-1]
                shown = (f"{k} = {_fmt_any(x) if isinstance(x, (dict, list)) else _fmt(x)}" for k, x in v.items())
                lines += [f"Values, {prof} at {label}: " + ", ".join(shown), ""]
        for r in mine:
            if r["status"] != "stable" or r.get("evaluation_error"):
                lines += [f"- {r['profile']}, {r['label']}: {r['status']} {r['reason']} "
                          f"{r.get('evaluation_error', '')}".rstrip()]
        for name in plots.get(case.name, []):
            lines += [f"![{name}]({name})", ""]
    path.write_text("\n".join(lines) + "\n")


def _positive(v):
    """Plottable on a log axis."""
    return v is not None and math.isfinite(v) and v > 0


def _fmt_any(x):
    if isinstance(x, dict):
        return "{" + ", ".join(f"{k}: {_fmt(v)}" for k, v in x.items()) + "}"
    return "[" + ", ".join(_fmt(v) for v in x) + "]"


def plot(out_dir, cases, rows, curves):
    """Write the PNGs; returns {case: [file names]}."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = {}
    for case in cases:
        mine = [r for r in rows if r["case"] == case.name]
        names = []
        fig, ax = plt.subplots(figsize=(6, 4.5))
        colours = {m: f"C{k}" for k, m in enumerate(case.metrics)}
        for prof in _profiles(mine):
            marker, line = STYLE.get(prof, ("^", ":"))
            for m in case.metrics:
                pts = [(r["wall_time_s"], r["errors"].get(m)) for r in mine if r["profile"] == prof]
                pts = [(w, e) for w, e in pts if _positive(e) and _positive(w)]
                if pts:
                    ax.loglog(*zip(*pts), marker=marker, ls=line, color=colours[m], label=f"{m} ({prof})")
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel("error")
        ax.set_title(f"{case.name}: error against wall time, both profiles", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6)
        names.append(_save(plt, fig, out_dir, f"{case.name}_error_vs_time.png"))
        cur = curves.get(case.name, {})
        if cur:
            finest = {prof: [r for r in mine if r["profile"] == prof][-1]["label"] for prof in cur}
            names.append(_curves(plt, out_dir, f"{case.name}_against_reference.png", cur, finest))
            suffixes = dict.fromkeys(k for c in cur.values() for k in c.get("more", {}))
            for suffix in suffixes:  # a case's further plots, e.g. a force profile
                more = {prof: c["more"][suffix] for prof, c in cur.items() if suffix in c.get("more", {})}
                names.append(_curves(plt, out_dir, f"{case.name}_{suffix}.png", more, finest))
        files[case.name] = names
    _overview(plt, out_dir, cases, rows)
    return files


def _curves(plt, out_dir, name, by_profile, label_run):
    """One plot of a case's curves for every profile ({profile: {"xlabel", "ylabel", "lines", "refs"}}),
    lines labelled with the profile and its run; the references drawn once."""
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for prof, cur in by_profile.items():
        line = STYLE.get(prof, ("^", ":"))[1]
        for label, x, y in cur["lines"]:
            ax.plot(x, y, ls=line, lw=1.1, label=f"{label} ({prof}, {label_run[prof]})")
    cur = next(iter(by_profile.values()))
    for label, x, y in cur["refs"]:
        ax.plot(x, y, "k.--" if len(x) > 2 else "k--", lw=0.8, ms=3, label=label or None)
    ax.set_xlabel(cur["xlabel"])
    ax.set_ylabel(cur["ylabel"])
    if cur.get("ylim"):  # a case may clip the axis to its reference's range (an outlier off the scale)
        ax.set_ylim(*cur["ylim"])
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return _save(plt, fig, out_dir, name)


def _overview(plt, out_dir, cases, rows):
    """Every case's headline error against wall time on one log-log plot."""
    fig, ax = plt.subplots(figsize=(7, 5))
    for k, case in enumerate(cases):
        m = next(iter(case.metrics))
        for prof in _profiles(rows):
            marker, line = STYLE.get(prof, ("^", ":"))
            pts = [(r["wall_time_s"], r["errors"].get(m)) for r in rows
                   if r["case"] == case.name and r["profile"] == prof]
            pts = [(w, e) for w, e in pts if _positive(e) and _positive(w)]
            if pts:
                ax.loglog(*zip(*pts), marker=marker, ls=line, color=f"C{k}", label=f"{case.name}: {m} ({prof})")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel("error (headline metric)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    _save(plt, fig, out_dir, "error_vs_wall_time.png")


def _save(plt, fig, out_dir, name):
    """Write a figure as a PNG in out_dir and return its file name."""
    fig.tight_layout()
    fig.savefig(out_dir / name, dpi=110)
    plt.close(fig)
    return name
