"""Writing a figure so that a reader never sees half of one (shared by the figure scripts)."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save(fig, out_dir, name):
    target = os.path.join(out_dir, name)
    tmp = os.path.join(out_dir, f".{name}.tmp.png")
    fig.savefig(tmp, dpi=150, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, target)  # readers see the old or the new figure, never half of one
