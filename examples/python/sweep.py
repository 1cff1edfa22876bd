# %% [markdown]
# # A damping sweep from Python
#
# Notebook-style (each `# %%` is a cell; Jupyter, VS Code and Spyder run them one by one):
# run the damped oscillator of examples/damped_oscillator.yaml for several dampings in this
# process, measure each step response, and plot them with matplotlib. As a script:
#
#     PYTHONPATH=build/python python3 examples/python/sweep.py            # from the repository
#     python3 examples/python/sweep.py --damping 0.2,1,4 --out sweep.png
#
# It writes the figure (default runs/python_sweep/sweep.png) and prints a table.

# %%
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # headless: files only (drop this line in a notebook)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import aidrive  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--diagram", default=os.path.join(here, "..", "damped_oscillator.yaml"))
parser.add_argument("--damping", default="0.2,0.4,0.7,1.0,2.0,4.0",
                    help="comma-separated values of params.damping [1/s]")
parser.add_argument("--omega2", type=float, default=4.0, help="params.omega2, stiffness / mass [1/s^2]")
parser.add_argument("--duration", type=float, default=45.0, help="simulated time per run [s]")
parser.add_argument("--out", default="runs/python_sweep/sweep.png", help="the figure")
args, _ = parser.parse_known_args()  # parse_known_args: a notebook kernel passes its own
dampings = [float(d) for d in args.damping.split(",")]

# %% [markdown]
# ## The runs
# `aidrive.run` takes the overrides `aidrive run --set` takes, as a dict; each log is a
# dict of numpy arrays by signal name, with units and labels in `log.attrs`.

# %%
logs = {d: aidrive.run(args.diagram, set={"params.damping": d, "params.omega2": args.omega2},
                       duration=args.duration)
        for d in dampings}


# %% [markdown]
# ## Step-response metrics
# The force steps from 0 to 1 at t = 1 s; x'' + damping x' + omega2 x = force settles at
# x = 1 / omega2, the target of both metrics (a lightly damped run has not settled by the
# end, so its last value would not do).

# %%
def overshoot(t, y, target, step_time=1.0):
    """Largest excursion past the target, % of the step."""
    after = t >= step_time
    step = target - y[after][0]
    return max(0.0, (y[after].max() - target) / step * 100.0)


def settling_time(t, y, target, step_time=1.0, band=0.02):
    """Time after the step after which y stays within band of the step around the target
    (NaN: not settled by the end of the run)."""
    step = target - y[t >= step_time][0]
    outside = np.nonzero(np.abs(y - target) > band * abs(step))[0]
    if len(outside) == 0:
        return 0.0
    return t[outside[-1] + 1] - step_time if outside[-1] + 1 < len(t) else float("nan")


target = 1.0 / args.omega2
rows = []
for d, log in logs.items():
    t, x = log["t"], log["plant.out[0]"]
    rows.append((d, overshoot(t, x, target), settling_time(t, x, target)))
print(f"{'damping [1/s]':>14} {'overshoot [%]':>14} {'settling 2% [s]':>16}")
for d, o, s in rows:
    print(f"{d:>14g} {o:>14.1f} {s:>16.2f}")

# %% [markdown]
# ## The figure: every response, and the metrics against the damping

# %%
fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(11, 4))
for d, log in logs.items():
    ax_t.plot(log["t"], log["plant.out[0]"], label=f"damping {d:g}")
unit = log.attrs["units"]["plant.out[0]"]
ax_t.set(xlabel="t [s]", ylabel="position" + (f" [{unit}]" if unit else ""),
         title="step responses")
ax_t.legend(fontsize="small")
ax_m.plot([r[0] for r in rows], [r[1] for r in rows], "o-", label="overshoot [%]")
ax_m.set(xlabel="damping [1/s]", xscale="log", ylabel="overshoot [%]", title="the sweep")
ax_m.set_xticks(dampings, [f"{d:g}" for d in dampings])
ax_s = ax_m.twinx()
ax_s.plot([r[0] for r in rows], [r[2] for r in rows], "s--", color="C1", label="settling [s]")
ax_s.set_ylabel("settling 2% [s]")
fig.tight_layout()
os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
fig.savefig(args.out, dpi=100)
print(f"figure: {args.out}")
