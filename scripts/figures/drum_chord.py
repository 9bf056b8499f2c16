"""The flat-surface chord of a drum analysis: the frame the continuum layer model is solved in.

The chord is the least-squares line through the central half of the free surface (analysis.json
`surface`, drum centre at the origin); s runs along it downslope from the foot of the
perpendicular from the drum centre, as the continuum model's s does (profile.csv).
"""
import math

import numpy as np


def surface_chord(surface):
    """(foot, t, slope): the chord's midpoint, its downslope unit vector, and dy/dx."""
    surface = np.asarray(surface)
    xs = surface[:, 0]
    central = np.abs(xs - xs.mean()) < 0.25 * (xs.max() - xs.min())
    slope, icpt = np.polyfit(surface[central, 0], surface[central, 1], 1)
    t = np.array([1.0, slope]) / math.hypot(1.0, slope)
    if slope > 0:  # downslope direction
        t = -t
    foot = np.array([-slope * icpt, icpt]) / (1 + slope * slope)
    return foot, t, slope


def along_chord(points, foot, t):
    """s of each (x, y) point: its distance along the chord from the foot, downslope positive."""
    return (np.asarray(points) - foot) @ t
