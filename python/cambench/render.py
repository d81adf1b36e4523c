"""CamEnv's render_mode="rgb_array": the encounter plane of the most dangerous predicted conjunction,
drawn as analysis/reproduce_figures.py draws geometry.png, in numpy alone (no plotting library).

The picture, size x size pixels, x to the right and y up, centred on the protected object:
- the combined hard-body disk at the origin (dark grey; at least 2 pixels across, so that it shows
  when the view spans kilometres);
- where the debris passes (red dot) with its 1-, 2- and 3-sigma ellipses of the combined position
  covariance, fading outwards;
- the axes through the origin (light grey);
- along the top, a bar whose length is the Pc on a log scale, from 1e-10 (empty) to 1 (full width).
The view spans 1.15 times the largest of |x| + 3.2 sigma_x, |y| + 3.2 sigma_y and 1.5 hard-body radii,
as the figure's does; with no conjunction ahead only the disk and the axes are drawn.
"""

import math

import numpy as np

_WHITE = np.array([255, 255, 255], dtype=np.uint8)
_AXES = np.array([210, 210, 210], dtype=np.uint8)
_BODY = np.array([60, 60, 60], dtype=np.uint8)
_DEBRIS = np.array([214, 39, 40], dtype=np.uint8)  # matplotlib's tab:red, as in the figure
_PC_BAR_HEIGHT = 6
_PC_DECADES = 10


def most_dangerous(predictions):
    """The found prediction of the largest Pc (the smallest miss among equal ones), or None."""
    found = [c for c in predictions if c.found]
    if not found:
        return None
    return max(found, key=lambda c: (c.pc, -c.miss_m))


def encounter_plane_image(plane, pc, size=400):
    """An (size, size, 3) uint8 picture of `plane` (a PredictedConjunction.encounter_plane dict, or
    None for no conjunction) with its Pc."""
    image = np.empty((size, size, 3), dtype=np.uint8)
    image[:] = _WHITE
    if plane is None:
        span = 1.0
        hbr = 0.1
    else:
        hbr = plane["hbr_m"]
        sx = math.sqrt(max(plane["cov_xx_m2"], 0.0))
        sy = math.sqrt(max(plane["cov_yy_m2"], 0.0))
        span = 1.15 * max(abs(plane["x_m"]) + 3.2 * sx, abs(plane["y_m"]) + 3.2 * sy, 1.5 * hbr)
        if not math.isfinite(span) or span <= 0.0:
            span = max(1.5 * hbr, 1.0)
    pixel = 2.0 * span / size
    centres = -span + (np.arange(size) + 0.5) * pixel
    x = centres[np.newaxis, :]
    y = centres[::-1, np.newaxis]  # row 0 is the top

    middle = size // 2
    image[middle, :] = _AXES
    image[:, middle] = _AXES

    disk = x * x + y * y <= max(hbr, pixel) ** 2
    image[disk] = _BODY

    if plane is not None:
        _draw_ellipses(image, x - plane["x_m"], y - plane["y_m"], plane, pixel)
        dot = (x - plane["x_m"]) ** 2 + (y - plane["y_m"]) ** 2 <= (2.5 * pixel) ** 2
        image[dot] = _DEBRIS
        _draw_pc_bar(image, pc)
    return image


def _draw_ellipses(image, dx, dy, plane, pixel):
    """Rings where the Mahalanobis distance is 1, 2 and 3, about a pixel wide whatever their shape."""
    cxx, cxy, cyy = plane["cov_xx_m2"], plane["cov_xy_m2"], plane["cov_yy_m2"]
    # A covariance too thin to draw is widened to a hundredth of a pixel: its rings then trace the
    # segment it collapses to.
    floor = (1e-2 * pixel) ** 2
    mean, half = (cxx + cyy) / 2, math.hypot((cxx - cyy) / 2, cxy)
    if not all(math.isfinite(v) for v in (cxx, cxy, cyy)) or mean + half <= 0.0:
        return
    if mean - half < floor:
        cxx, cyy = cxx + floor, cyy + floor
    det = cxx * cyy - cxy * cxy
    if det <= 0.0:
        return
    ixx, ixy, iyy = cyy / det, -cxy / det, cxx / det
    gx = ixx * dx + ixy * dy
    gy = ixy * dx + iyy * dy
    m = np.sqrt(np.maximum(dx * gx + dy * gy, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        gradient = np.hypot(gx, gy) / m  # |grad m| per metre
    width = 0.75 * gradient * pixel
    for k in (1, 2, 3):
        ring = np.abs(m - k) <= width
        shade = 0.45 + 0.55 * (1.0 - 0.25 * k)  # the figure's alpha 0.75, 0.5, 0.25, on white
        colour = (_WHITE * (1.0 - shade) + _DEBRIS * shade).astype(np.uint8)
        image[ring] = colour


def _draw_pc_bar(image, pc):
    size = image.shape[1]
    if not (pc > 0.0 and math.isfinite(pc)):
        return
    fraction = min(max((math.log10(pc) + _PC_DECADES) / _PC_DECADES, 0.0), 1.0)
    image[:_PC_BAR_HEIGHT, : int(round(fraction * size))] = _DEBRIS
