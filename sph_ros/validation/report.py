"""The validation report: results.json, report.md and the PNG plots (error against wall time on
log-log axes per case, and each case's finest run against its reference)."""
import json
import math

from . import metrics as mt


def _fmt(v, digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    return str(v)


def summarise(cases, rows):
    """Per case: the observed convergence order of every metric (error ~ dx^p)."""
    out = {}
    for case in cases:
        mine = [r for r in rows if r["case"] == case.name]
        out[case.name] = {m: mt.convergence_order([r["dx"] for r in mine], [r["errors"].get(m) for r in mine])
                          for m in case.metrics}
    return out


def write_json(path, cases, rows, orders, meta):
    doc = {"meta": meta,
           "cases": {c.name: {"title": c.title, "scene": str(c.scene), "reference": c.reference, "metrics": c.metrics,
                              "seed": c.seed, "convergence_order": orders[c.name],
                              "runs": [r for r in rows if r["case"] == c.name]} for c in cases}}
    path.write_text(json.dumps(doc, indent=2, default=float, allow_nan=True))


def write_markdown(path, cases, rows, orders, meta, plots):
    lines = ["# Validation report", "",
             f"`{meta['command']}` — {meta['mode']} resolutions, {meta['threads']} Numba thread(s) per run, runs one "
             f"after another; started {meta['started']}, {meta['total_wall_s']:.0f} s in all.", "",
             "Wall time is the run's elapsed time after its first step (which includes Numba's compile or cache "
             "load), measurements included; particle-steps/s is the solver's alone. Errors are relative "
             "(dimensionless) unless the metric's name gives a unit. The observed order p fits error ~ dx^p "
             "over the resolutions run (negative: the error grows as dx shrinks).", ""]
    for case in cases:
        mine = [r for r in rows if r["case"] == case.name]
        lines += [f"## {case.name}: {case.title}", "", f"Scene: `{case.scene.name}`. Reference: {case.reference}.", ""]
        if case.seed:
            lines += [f"The seed reports: {case.seed}.", ""]
        lines += ["Metrics:", ""] + [f"- `{m}`: {d}" for m, d in case.metrics.items()] + [""]
        head = ["resolution", "particles", "steps", "wall s", "particle-steps/s", "status"] + list(case.metrics)
        lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for r in mine:
            cells = [r["label"], str(r["particles"]), str(r["steps"]), _fmt(r["wall_time_s"]),
                     _fmt(r["particle_steps_per_s"]), r["status"]] + [_fmt(r["errors"].get(m)) for m in case.metrics]
            lines.append("| " + " | ".join(cells) + " |")
        lines += ["", "Observed order p: " + ", ".join(f"`{m}` {_fmt(p, 2)}" for m, p in orders[case.name].items()), ""]
        vals = [(r["label"], r["values"]) for r in mine if r["values"]]
        if vals:
            label, v = vals[-1]
            shown = (f"{k} = {_fmt_any(x) if isinstance(x, (dict, list)) else _fmt(x)}" for k, x in v.items())
            lines += [f"Values at {label}: " + ", ".join(shown), ""]
        for r in mine:
            if r["status"] != "stable" or r.get("evaluation_error"):
                lines += [f"- {r['label']}: {r['status']} {r['reason']} {r.get('evaluation_error', '')}".rstrip()]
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
        fig, ax = plt.subplots(figsize=(5.5, 4))
        for m in case.metrics:
            pts = [(r["wall_time_s"], r["errors"].get(m)) for r in mine]
            pts = [(w, e) for w, e in pts if _positive(e) and _positive(w)]
            if pts:
                ax.loglog(*zip(*pts), "o-", label=m)
        ax.set_xlabel("wall time [s]")
        ax.set_ylabel("error")
        ax.set_title(case.name, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
        names.append(_save(plt, fig, out_dir, f"{case.name}_error_vs_time.png"))
        cur = curves.get(case.name)
        if cur:
            names.append(_curves(plt, out_dir, f"{case.name}_against_reference.png", cur, mine[-1]["label"]))
            for suffix, more in cur.get("more", {}).items():  # a case's further plots, e.g. a force profile
                names.append(_curves(plt, out_dir, f"{case.name}_{suffix}.png", more, mine[-1]["label"]))
        files[case.name] = names
    _overview(plt, out_dir, cases, rows)
    return files


def _curves(plt, out_dir, name, cur, label_run):
    """One plot of a case's curves ({"xlabel", "ylabel", "lines", "refs"}, lines labelled with the run)."""
    fig, ax = plt.subplots(figsize=(6, 4))
    for label, x, y in cur["lines"]:
        ax.plot(x, y, "-", lw=1.2, label=f"{label} ({label_run})")
    for label, x, y in cur["refs"]:
        ax.plot(x, y, "k.--" if len(x) > 2 else "k--", lw=0.8, ms=3, label=label or None)
    ax.set_xlabel(cur["xlabel"])
    ax.set_ylabel(cur["ylabel"])
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    return _save(plt, fig, out_dir, name)


def _overview(plt, out_dir, cases, rows):
    """Every case's headline error against wall time on one log-log plot."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for case in cases:
        m = next(iter(case.metrics))
        pts = [(r["wall_time_s"], r["errors"].get(m)) for r in rows if r["case"] == case.name]
        pts = [(w, e) for w, e in pts if _positive(e) and _positive(w)]
        if pts:
            ax.loglog(*zip(*pts), "o-", label=f"{case.name}: {m}")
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
