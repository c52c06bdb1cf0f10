"""The figures of `forcechain report`, one function per figure. Each takes the open results.h5
(h5py.File or None), the parsed summary.json and the output path, draws one PNG and returns
its caption; it raises report_io.Skip when the data it needs is not in the run."""

import numpy as np
import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection, PatchCollection, PolyCollection  # noqa: E402
from matplotlib.colors import ListedColormap, Normalize, TwoSlopeNorm  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle, Patch  # noqa: E402

from report_io import Skip, attrs, need, save_figure  # noqa: E402

QUANTITY = {"normal_force": ("f_n", "N"), "tensile_force": ("|f_n|", "N"),
            "tangential_force": ("|f_t|", "N")}
PHASES = {0: ("void", "#f2f2f2"), 1: ("particle", "#d9b382"), 2: ("matrix", "#4f7fb0")}
COMPRESSIVE, TENSILE = "#b2182b", "#2166ac"


# --- small helpers ----------------------------------------------------------------------------

def histogram(h5, group):
    """(edges, density) of a stored PDF."""
    edges, density = need(h5, group + "/edges", group + "/density")
    return np.asarray(edges[()], float), np.asarray(density[()], float)


def centres(edges, logarithmic):
    return np.sqrt(edges[1:] * edges[:-1]) if logarithmic else 0.5 * (edges[1:] + edges[:-1])


def mass(edges, density, lo, hi):
    """Probability of [lo, hi] under a histogram (partial bins counted pro rata)."""
    left, right = np.maximum(edges[:-1], lo), np.minimum(edges[1:], hi)
    return float(np.sum(density * np.clip(right - left, 0, None)))


def length_scale(extent):
    """Factor and unit label for coordinates: mm for samples below 0.1 m, else m."""
    return (1e3, "mm") if extent < 0.1 else (1.0, "m")


def fmt(x):
    return f"{x:.3g}"


def dim_of(h5, summary):
    if "dim" in summary:
        return int(summary["dim"])
    if h5 is not None and "dim" in h5.attrs:
        return int(h5.attrs["dim"])
    raise Skip("neither summary.json nor results.h5 gives the dimension")


def mid_slab(z, width):
    """Mask of the values within width/2 of the mid-plane of their range (3D slices)."""
    mid = 0.5 * (z.min() + z.max())
    return np.abs(z - mid) <= 0.5 * width, mid


def plane_axes(ax, scale, unit, box_min, box_max, horizontal="x", vertical="y"):
    ax.set_aspect("equal")
    ax.set_xlim(box_min[0] * scale, box_max[0] * scale)
    ax.set_ylim(box_min[1] * scale, box_max[1] * scale)
    ax.set_xlabel(f"{horizontal} ({unit})")
    ax.set_ylabel(f"{vertical} ({unit})")


# --- PDFs of forces with their fits (physics.md §7) -------------------------------------------

FIT_NAMES = {"exponential_tail_mle": "exponential tail (MLE)",
             "exponential_tail_lsq": "exponential tail (LSQ)",
             "power_law_mle": "power law (MLE)", "power_law_lsq": "power law (LSQ)",
             "two_part_mle": "two-part form (MLE)",
             "alternative_form_nlls": "a(1 − b e^(−f²)) e^(−βf)"}


def stored_fits(group):
    """[(fit name, attributes, reason or None)] of <group>/fits/<fit>, in FIT_NAMES order. A
    failed fit (attribute failed) has no parameters: only its reason."""
    if "fits" not in group:
        return []
    out = []
    for name in [n for n in FIT_NAMES if n in group["fits"]] + \
            sorted(n for n in group["fits"] if n not in FIT_NAMES):
        g = group["fits"][name]
        failed = bool(g.attrs.get("failed", False))
        reason = g.attrs.get("reason", "no reason recorded") if failed else None
        if isinstance(reason, bytes):
            reason = reason.decode()
        out.append((name, attrs(g), reason))
    return out


def fit_curves(fits, edges, density):
    """(label, f-range, P(f)) of each fit that did not fail. Fits known only up to a factor
    (exponential tail, power law) are scaled to hold the sample's probability over their
    range."""
    curves = []
    for name, a, reason in fits:
        if reason is not None:
            continue
        label = FIT_NAMES.get(name, name)
        if name.startswith("exponential_tail"):
            b, lo, hi = a["beta"], a["range_min"], a["range_max"]
            w = mass(edges, density, lo, hi)
            norm = (hi - lo) if abs(b * (hi - lo)) < 1e-12 else -np.expm1(-b * (hi - lo)) / b
            curves.append((f"{label}: β = {fmt(b)} ± {fmt(a['beta_uncertainty'])}, "
                           f"f ∈ [{fmt(lo)}, {fmt(hi)}]", (lo, hi),
                           lambda f, b=b, lo=lo, w=w, n=norm: w * np.exp(-b * (f - lo)) / n))
        elif name.startswith("power_law"):
            al, lo, hi = a["alpha"], a["range_min"], a["range_max"]
            w = mass(edges, density, lo, hi)
            e = 1 - al
            norm = np.log(hi / lo) if abs(e) < 1e-9 else (hi ** e - lo ** e) / e
            curves.append((f"{label}: α = {fmt(al)} ± {fmt(a['alpha_uncertainty'])}, "
                           f"f ∈ [{fmt(lo)}, {fmt(hi)}]", (lo, hi),
                           lambda f, al=al, w=w, n=norm: w * f ** (-al) / n))
        elif name == "two_part_mle":
            al, b, A = a["alpha"], a["beta"], a["A"]
            curves.append((f"{label}: A = {fmt(A)}, α = {fmt(al)}, β = {fmt(b)}", (0, np.inf),
                           lambda f, al=al, b=b, A=A: np.where(
                               f < 1, A * np.power(np.maximum(f, 1e-300), -al),
                               A * np.exp(b * (1 - f)))))
        elif name == "alternative_form_nlls":
            aa, bb, b = a["a"], a["b"], a["beta"]
            curves.append((f"{label}: a = {fmt(aa)}, b = {fmt(bb)}, β = {fmt(b)}", (0, np.inf),
                           lambda f, aa=aa, bb=bb, b=b:
                           aa * (1 - bb * np.exp(-f * f)) * np.exp(-b * f)))
    return curves


def force_pdf(h5, summary, path, method, quantity):
    group = need(h5, f"/analysis/{method}/{quantity}")
    a = attrs(group)
    edges, density = histogram(h5, group.name + "/pdf_linear")
    log_pdf = group.name + "/pdf_log" in h5
    ledges, ldensity = histogram(h5, group.name + "/pdf_log") if log_pdf else (edges, density)
    symbol, unit = QUANTITY[quantity]
    fits = stored_fits(group) if quantity == "normal_force" else []
    curves = fit_curves(fits, edges, density)
    failed = [(FIT_NAMES.get(name, name), reason) for name, _, reason in fits
              if reason is not None]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.2 + 0.25 * (len(curves) + len(failed))))
    for ax, (e, d, lg) in zip(axes, ((edges, density, False), (ledges, ldensity, log_pdf))):
        x = centres(e, lg)
        keep = (d > 0) & (x > 0 if ax is axes[1] else True)
        ax.plot(x[keep], d[keep], "o", color="k", ms=4, label="PDF of the run")
        lo, hi = (x[keep].min(), e[-1]) if keep.any() else (e[0], e[-1])
        grid = np.geomspace(lo, hi, 400) if ax is axes[1] \
            else np.linspace(max(e[0], 1e-9), e[-1], 400)
        for (label, (f0, f1), P), colour in zip(curves, plt.cm.tab10.colors[1:]):
            g = grid[(grid >= f0) & (grid <= f1)]
            if g.size:
                with np.errstate(all="ignore"):
                    ax.plot(g, P(g), "-", color=colour, lw=1.6, label=label)
        ax.set_yscale("log")
        if keep.any():
            ax.set_ylim(d[keep].min() / 5, d[keep].max() * 5)
        if ax is axes[1]:
            ax.set_xscale("log")
        ax.set_xlabel(f"{symbol}/⟨{symbol}⟩   (⟨{symbol}⟩ = {fmt(a.get('reference', np.nan))} {unit})")
        ax.set_ylabel("P  (probability density, 1)")
        ax.set_title(("lin–log" if ax is axes[0] else "log–log") +
                     (", logarithmic bins" if lg else ", linear bins"))
    handles, labels = axes[0].get_legend_handles_labels()
    for label, _ in failed:  # named in the legend, not drawn
        handles.append(Line2D([], [], ls="none"))
        labels.append(f"{label}: fit failed, not drawn (reason in the caption)")
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=8, frameon=False)
    fig.suptitle(f"{method}: PDF of {quantity.replace('_', ' ')}s ({int(a.get('samples', 0))} contacts)")
    fig.tight_layout(rect=(0, 0.01 + 0.03 * ((len(labels) + 1) // 2), 1, 1))
    save_figure(fig, path)
    drawn = (f"; {len(curves)} fits drawn (exponential-tail and power-law fits scaled to hold "
             f"the sample's probability over their range)") if curves else ""
    # A failed fit is not drawn: the caption says so, with why (analysis::check_fit).
    not_drawn = "".join(f"; {label}: fit failed: {reason}" for label, reason in failed)
    return (f"PDF of {quantity.replace('_', ' ')}s of the {method} network normalised by their "
            f"mean, lin–log and log–log{drawn}{not_drawn}")


# --- fabric and force anisotropy (analysis/fabric.h) -----------------------------------------

def fabric_groups(h5):
    """Paths of every /analysis/.../fabric group with a rose (one per analysed network, any
    name: /analysis/md/fabric, /analysis/md/phases/2/fabric, ...), in file order."""
    if h5 is None or "/analysis" not in h5:
        return []
    found = []
    h5["/analysis"].visititems(
        lambda name, obj: found.append("/analysis/" + name)
        if name.split("/")[-1] == "fabric" and hasattr(obj, "keys") and "rose" in obj else None)
    return found


def _mirrored(theta, values, dim):
    """Plot angles and values of a rose over the whole circle. 2D: θ from the x axis on
    [0, π), repeated at θ + π. 3D: θ from the major stress axis on [0, π/2], drawn with that
    axis vertical and mirrored into the four quadrants of the meridian plane."""
    theta, values = np.asarray(theta, float), np.asarray(values, float)
    if dim == 2:
        return np.concatenate([theta, theta + np.pi]), np.concatenate([values, values])
    psi = np.pi / 2 - theta
    return (np.concatenate([psi, np.pi - psi[::-1], np.pi + psi, 2 * np.pi - psi[::-1]]),
            np.concatenate([values, values[::-1], values, values[::-1]]))


def fabric_rose(h5, summary, path, group):
    g = need(h5, group)
    rose = need(h5, group + "/rose")
    dim = dim_of(h5, summary)
    a = attrs(g)
    edges = rose["edges"][()]
    centre = 0.5 * (edges[1:] + edges[:-1])
    width = edges[1] - edges[0]
    mean_fn = a["mean_normal_force"]
    model_angle = rose["model_angle"][()]
    panels = [
        ("contact-normal density E(θ)", rose["contact_density"][()],
         rose["model_contact_density"][()], "1/rad" if dim == 2 else "1/sr"),
        ("mean normal force ⟨f_n⟩(θ)/⟨f_n⟩", rose["mean_normal_force"][()] / mean_fn,
         rose["model_mean_normal_force"][()] / mean_fn, "1"),
        ("mean tangential force |⟨f_t⟩(θ)|/⟨f_n⟩", rose["mean_tangential_force"][()] / mean_fn,
         rose["model_mean_tangential_force"][()] / mean_fn, "1")]
    fig, axes = plt.subplots(1, 3, figsize=(15, 5.6), subplot_kw={"projection": "polar"})
    for ax, (title, data, model, unit) in zip(axes, panels):
        data = np.nan_to_num(data)  # an empty bin (NaN mean force) draws no bar
        positive = data >= 0
        for sel, face in ((positive, "#4f7fb0"), (~positive, "white")):
            t, v = _mirrored(centre[sel], np.abs(data[sel]), dim)
            ax.bar(t, v, width=width, facecolor=face, edgecolor="#2b4c70", lw=0.6, alpha=0.8)
        t, v = _mirrored(model_angle, np.abs(model), dim)
        order = np.argsort(t)
        ax.plot(np.append(t[order], t[order][0]), np.append(v[order], v[order][0]), "-",
                color=COMPRESSIVE, lw=1.6)
        ax.set_title(f"{title} ({unit})", fontsize=9)
        ax.tick_params(labelsize=7)
    if dim == 3:
        for ax in axes:
            ax.set_xticks(np.radians([0, 45, 90, 135, 180, 225, 270, 315]))
            ax.set_xticklabels(["90°", "45°", "0° (σ₁)", "45°", "90°", "45°", "0°", "45°"])
    name = group[len("/analysis/"):-len("/fabric")].replace("/", " ")
    fig.suptitle(
        f"{name}: fabric and force anisotropy ({int(a.get('contacts', 0))} {g.attrs.get('counted', '')} "
        f"contacts): a_c = {fmt(a['a_c'])}, a_n = {fmt(a['a_n'])}, a_t = {fmt(a['a_t'])}; "
        f"q/p = {fmt(a['stress_ratio'])} against {'(a_c + a_n + a_t)/2' if dim == 2 else '(2/5)(a_c + a_n + a_t)'}"
        f" = {fmt(a['stress_ratio_estimate'])} ({100 * a['relative_difference']:+.1f} %)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    save_figure(fig, path)
    plane = ("angle θ from the x axis" if dim == 2 else
             "angle θ from the major principal stress direction σ₁ (drawn vertical), the "
             "contacts of each band of θ averaged over the azimuth about σ₁: a meridian section "
             "through σ₁, exact for a state axisymmetric about it")
    relation = ("q/p = (σ₁ − σ₂)/(σ₁ + σ₂) against (a_c + a_n + a_t)/2" if dim == 2 else
                "q/p = (σ₁ − σ₃)/(σ₁ + σ₂ + σ₃) against (2/5)(a_c + a_n + a_t)")
    return (f"Fabric of the {name} network: histograms (bars, 10° bins) of the contact-normal "
            f"density, of the mean normal force and of the mean tangential force (open bars: "
            f"negative, drawn by magnitude) by the {plane}; red: the harmonic model with the "
            f"fitted anisotropies (analysis/fabric.h); {relation}, q/p from the network's own "
            f"Love–Weber stress")


# --- force network ---------------------------------------------------------------------------

def _draw_network(ax, h5, method):
    """Draws one method's force network on ax; returns (where, contacts, f_max)."""
    centre, radius = need(h5, "/packing/center", "/packing/radius")
    pairs, fn = need(h5, f"/contacts/{method}/pairs", f"/contacts/{method}/normal_force")
    centre, radius, pairs, fn = centre[()], radius[()], pairs[()].astype(int), fn[()]
    dim = centre.shape[1]
    if fn.size == 0:
        raise Skip(f"the {method} network has no contacts")
    box_min, box_max = centre.min(0) - radius.max(), centre.max(0) + radius.max()
    pk = h5["/packing"].attrs
    if "box_min" in pk and "box_max" in pk:
        box_min, box_max = np.asarray(pk["box_min"], float), np.asarray(pk["box_max"], float)
    where = "the whole sample"
    shown_particles = np.arange(len(radius))
    section = radius
    if dim == 3:
        width = 3 * 2 * radius.mean()
        in_slab, mid = mid_slab(centre[:, 2], width)
        mid_contact = 0.5 * (centre[pairs[:, 0], 2] + centre[pairs[:, 1], 2])
        keep = np.abs(mid_contact - mid) <= 0.5 * width
        pairs, fn = pairs[keep], fn[keep]
        dz = np.abs(centre[:, 2] - mid)
        shown_particles = np.nonzero(dz < radius)[0]
        section = np.sqrt(np.clip(radius ** 2 - dz ** 2, 0, None))
        where = f"a slice {fmt(width)} m (3 mean diameters) thick around the mid-plane z = {fmt(mid)} m"
    scale, unit = length_scale(float(np.max(box_max[:2] - box_min[:2])))
    xy = centre[:, :2] * scale
    ax.add_collection(PatchCollection([Circle(xy[i], section[i] * scale) for i in shown_particles],
                                      facecolor="#f4f4f4", edgecolor="#b0b0b0", lw=0.4))
    fmax = np.abs(fn).max() if fn.size else 1.0
    for sign, colour in ((1, COMPRESSIVE), (-1, TENSILE)):
        sel = sign * fn > 0
        if sel.any():
            segs = np.stack([xy[pairs[sel, 0]], xy[pairs[sel, 1]]], axis=1)
            ax.add_collection(LineCollection(segs, linewidths=0.3 + 4.7 * np.abs(fn[sel]) / fmax,
                                             colors=colour, capstyle="round"))
    plane_axes(ax, scale, unit, box_min, box_max)
    ax.legend(handles=[Line2D([], [], color=COMPRESSIVE, lw=3, label="compressive"),
                       Line2D([], [], color=TENSILE, lw=3, label="tensile")],
              title=f"line width ∝ |f_n| (max {fmt(fmax)} N)", fontsize=8, title_fontsize=8,
              loc="upper right", framealpha=0.9)
    ax.set_title(f"{method} force network ({len(fn)} contacts)")
    return where, len(fn), fmax


def force_network(h5, summary, path, method):
    fig, ax = plt.subplots(figsize=(7.5, 7.5))
    where, _, _ = _draw_network(ax, h5, method)
    fig.tight_layout()
    save_figure(fig, path)
    return (f"Force network of the {method} contacts ({where}): segments between particle "
            f"centres, width ∝ |f_n|, compressive red, tensile blue")


def networks_side_by_side(h5, summary, path, a, b):
    """Two methods' force networks on one packing, side by side, each scaled by its own
    largest force (the methods' force levels differ)."""
    fig, axes = plt.subplots(1, 2, figsize=(14, 7))
    where, na, fa = _draw_network(axes[0], h5, a)
    _, nb, fb = _draw_network(axes[1], h5, b)
    (x0, x1), (y0, y1) = axes[0].get_xlim(), axes[0].get_ylim()
    fig.set_size_inches(14, max(3.0, 7 * abs(y1 - y0) / max(abs(x1 - x0), 1e-300) + 1.2))
    fig.tight_layout()
    save_figure(fig, path)
    return (f"The {a} (left, {na} contacts, largest |f_n| {fmt(fa)} N) and {b} (right, {nb} "
            f"contacts, {fmt(fb)} N) force networks on one packing ({where}); each line width "
            f"∝ |f_n| over its own network's largest")


def fem_node_stress_pdf(h5, summary, path):
    """σ_yy at the lattice nodes from the LEM and from the continuum (the fem stage's
    comparison), per phase, weighted by the nodes' Voronoi volumes."""
    lem, fem, phase, volume = need(h5, "/lem/node_stress", "/fem/node_stress",
                                   "/lattice/node_phase", "/lattice/node_volume")
    lem, fem, phase, volume = lem[()][:, 1, 1], fem[()][:, 1, 1], phase[()], volume[()]
    stats = summary.get("fem", {}).get("stress_yy_distribution", {})
    found = [(name, code) for name, code in (("particle", 1), ("matrix", 2))
             if (phase == code).sum() >= 10]
    if not found:
        raise Skip("fewer than 10 lattice nodes per phase")
    fig, axes = plt.subplots(1, len(found), figsize=(6 * len(found), 4.6), squeeze=False)
    reference = np.average(fem, weights=volume)
    for ax, (name, code) in zip(axes[0], found):
        sel = phase == code
        lo, hi = np.percentile(np.concatenate([lem[sel], fem[sel]]) / reference, [0.5, 99.5])
        bins = np.linspace(lo, hi, 41)
        for values, colour, label in ((lem[sel], COMPRESSIVE, "LEM"), (fem[sel], TENSILE, "FEM")):
            d, e = np.histogram(values / reference, bins=bins, weights=volume[sel], density=True)
            ax.plot(centres(e, False), d, "o-", ms=3, color=colour, label=label)
        ks = stats.get(name, {}).get("ks_distance")
        ax.set_xlabel("σ_yy/⟨σ_yy⟩_FEM (1)")
        ax.set_ylabel("P  (probability density, 1)")
        ax.set_title(f"{name} nodes ({sel.sum()})" + (f": KS distance {fmt(ks)}" if ks is not None else ""))
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
    return ("σ_yy at the lattice nodes from the LEM and from the continuum evaluated there, per "
            "phase, volume-weighted, over the continuum's mean (⟨σ_yy⟩_FEM = "
            f"{fmt(reference)} Pa)")


# --- node stresses ---------------------------------------------------------------------------

def _cells(h5):
    """Polygons of the 2D Voronoi cells of the lattice nodes, or None if not stored."""
    if "/lattice/node_cell_offsets" not in h5 or "/lattice/node_cell_vertices" not in h5:
        return None
    offsets = h5["/lattice/node_cell_offsets"][()]
    vertices = h5["/lattice/node_cell_vertices"][()]
    if vertices.ndim != 2 or vertices.shape[1] != 2:
        return None
    return [vertices[offsets[a]:offsets[a + 1]] for a in range(len(offsets) - 1)]


def cut_plane(summary, box_min, box_max):
    """(axis, position, the two in-plane axes) of Report/Cut plane ('y = mid' by default)."""
    text = summary.get("report", {}).get("cut_plane", "y = mid")
    name, where = (part.strip() for part in text.split("="))
    axis = "xyz".index(name)
    position = 0.5 * (box_min[axis] + box_max[axis]) if where == "mid" else float(where)
    return axis, position, [k for k in range(3) if k != axis]


def _cut_cells(h5, axis, position):
    """The sections of the 3D Voronoi cells (convex polyhedra, /lattice/node_cell_faces) by the
    plane x_axis = position: (node indices, polygons in the plane's other two coordinates), or
    None if the cells are not stored."""
    if "/lattice/node_cell_face_offsets" not in h5:
        return None
    offsets = h5["/lattice/node_cell_face_offsets"][()]
    streams = h5["/lattice/node_cell_faces"][()]
    vertices = h5["/lattice/cell_vertices"][()]
    position_of = h5["/lattice/node_position"][()]
    others = [k for k in range(3) if k != axis]
    # A cell reaches at most a few spacings from its node: only those nodes are cut.
    span = np.ptp(vertices, axis=0)
    spacing = (np.prod(span) / len(position_of)) ** (1 / 3)
    nodes, polygons = [], []
    for a in np.nonzero(np.abs(position_of[:, axis] - position) < 4 * spacing)[0]:
        stream = streams[offsets[a]:offsets[a + 1]]
        faces, k = [], 1
        for _ in range(int(stream[0]) if len(stream) else 0):
            n = int(stream[k])
            faces.append(stream[k + 1:k + 1 + n])
            k += n + 1
        if not faces:
            continue
        # Half-open, so that a face lying in the plane belongs to one of its two cells: the one
        # below it.
        heights = vertices[np.concatenate(faces), axis] - position
        if not (heights.min() < 0 <= heights.max()):
            continue
        points = []
        for ids in faces:
            face = vertices[ids]
            h = face[:, axis] - position
            n = len(ids)
            for i in range(n):
                j = (i + 1) % n
                if h[i] == 0:
                    points.append(face[i, others])
                elif h[i] * h[j] < 0:
                    t = h[i] / (h[i] - h[j])
                    points.append((face[i] + t * (face[j] - face[i]))[others])
        if len(points) < 3:
            continue
        points = np.unique(np.round(np.array(points), 15), axis=0)
        if len(points) < 3:
            continue
        centre = points.mean(0)
        order = np.argsort(np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0]))
        nodes.append(a)
        polygons.append(points[order])
    return np.array(nodes, int), polygons


def _node_map(h5, summary, values, cmap, norm, title, path):
    """Node values drawn on the Voronoi cells (2D), on the cells' sections by Report/Cut plane
    (3D), or as a scatter of the nodes (cells missing; 3D: the nodes of a thin slice around the
    plane). Returns the kind of map drawn."""
    position = need(h5, "/lattice/node_position")[()]
    dim = position.shape[1]
    box_min, box_max = position.min(0), position.max(0)
    axes = [0, 1]
    if dim == 3:
        axis, where, axes = cut_plane(summary, box_min, box_max)
    scale, unit = length_scale(float(np.max(box_max[axes] - box_min[axes])))
    cells = _cells(h5) if dim == 2 else None
    cut = _cut_cells(h5, axis, where) if dim == 3 else None
    fig, ax = plt.subplots(figsize=(8.2, 7.2))
    if cells is not None:
        artist = PolyCollection([c * scale for c in cells], array=values, cmap=cmap, norm=norm,
                                edgecolors="face", linewidths=0.1)
        ax.add_collection(artist)
        kind = "Voronoi cells of the lattice nodes"
    elif cut is not None and len(cut[0]):
        nodes, polygons = cut
        artist = PolyCollection([c * scale for c in polygons], array=values[nodes], cmap=cmap,
                                norm=norm, edgecolors="face", linewidths=0.1)
        ax.add_collection(artist)
        # The sections tile the plane's cut of the solid: the whole section of a lattice
        # without pores.
        area = sum(0.5 * abs(np.dot(c[:, 0], np.roll(c[:, 1], -1)) -
                             np.dot(c[:, 1], np.roll(c[:, 0], -1))) for c in polygons)
        section = float(np.prod(box_max[axes] - box_min[axes]))
        kind = (f"sections of the Voronoi cells by the plane {'xyz'[axis]} = {fmt(where)} m "
                f"({len(nodes)} cells covering {area / section:.6f} of the box's section)")
    else:
        sel = np.ones(len(position), bool)
        kind = "lattice nodes (Voronoi cells not stored)"
        if dim == 3:
            spacing = (np.prod(box_max - box_min) / len(position)) ** (1 / 3)
            sel = np.abs(position[:, axis] - where) <= spacing
            kind = (f"lattice nodes within {fmt(spacing)} m of the plane {'xyz'[axis]} = "
                    f"{fmt(where)} m")
        artist = ax.scatter(position[sel, axes[0]] * scale, position[sel, axes[1]] * scale,
                            c=values[sel], cmap=cmap, norm=norm, s=4, marker="s", linewidths=0)
    plane_axes(ax, scale, unit, box_min[axes], box_max[axes], "xyz"[axes[0]], "xyz"[axes[1]])
    ax.set_title(title)
    return fig, ax, artist, kind


def stress_component(h5):
    """The analysed node-stress component (group /analysis/node_stress_<c>), else the vertical
    one (yy in 2D, zz in 3D)."""
    if h5 is not None and "/analysis" in h5:
        for name in h5["/analysis"]:
            if name.startswith("node_stress_"):
                return name[len("node_stress_"):]
    three = h5 is not None and "/lem/node_stress" in h5 and h5["/lem/node_stress"].shape[-1] == 3
    return "zz" if three else "yy"


def node_stress_map(h5, summary, path):
    stress = need(h5, "/lem/node_stress")[()]
    comp = stress_component(h5)
    i, j = "xyz".index(comp[0]), "xyz".index(comp[1])
    s = stress[:, i, j]
    group = f"/analysis/node_stress_{comp}/all"
    mean = float(h5[group].attrs["reference"]) if group in h5 and "reference" in h5[group].attrs \
        else float(s.mean())
    if mean == 0:
        raise Skip(f"⟨σ_{comp}⟩ = 0: nothing to normalise by")
    ratio = s / mean
    lo, hi = np.percentile(ratio, [1, 99])
    norm = TwoSlopeNorm(0.0, lo, hi) if lo < 0 < hi else Normalize(lo, hi)
    fig, ax, artist, kind = _node_map(h5, summary, ratio, "RdBu_r", norm,
                                      f"σ_{comp}/⟨σ_{comp}⟩, ⟨σ_{comp}⟩ = {fmt(mean)} Pa", path)
    ax.set_facecolor("0.75")  # pores: no lattice node
    bar = fig.colorbar(artist, ax=ax, extend="both", shrink=0.85,
                       label=f"σ_{comp}/⟨σ_{comp}⟩ (1; colour range: 1st–99th percentile)")
    if lo < 0 < hi:  # TwoSlopeNorm's default ticks leave the short side bare
        ticks = np.concatenate([matplotlib.ticker.MaxNLocator(3).tick_values(lo, 0),
                                matplotlib.ticker.MaxNLocator(6).tick_values(0, hi)])
        bar.set_ticks(np.unique(ticks[(ticks >= lo) & (ticks <= hi)]))
    fig.tight_layout()
    save_figure(fig, path)
    sign = "compressive" if mean < 0 else "tensile"
    return (f"Node stress σ_{comp} normalised by its mean ⟨σ_{comp}⟩ = {fmt(mean)} Pa "
            f"({sign} on average; red: same sign as the mean"
            f"{', grey: pores' if 'cells' in kind and 'not' not in kind else ''}) on the {kind}")


def node_phase_map(h5, summary, path):
    phase = need(h5, "/lattice/node_phase")[()].astype(int)
    codes = sorted(PHASES)
    cmap = ListedColormap([PHASES[c][1] for c in codes])
    fig, ax, _, kind = _node_map(h5, summary, phase, cmap, Normalize(-0.5, len(codes) - 0.5),
                                 "node phases", path)
    ax.legend(handles=[Patch(color=PHASES[c][1], label=f"{PHASES[c][0]} ({np.sum(phase == c)})")
                       for c in codes if np.any(phase == c)] +
              [Patch(facecolor="white", edgecolor="0.6", label="pores (no lattice node)")],
              loc="upper right", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
    return f"Phase of each lattice node (particle, matrix, void) on the {kind}"


def node_stress_pdf(h5, summary, path):
    comp = stress_component(h5)
    root = need(h5, f"/analysis/node_stress_{comp}")
    found = [p for p in ("all", "particle", "matrix") if p in root and "pdf_linear" in root[p]]
    if not found:
        raise Skip(f"/analysis/node_stress_{comp} holds no per-phase PDF")
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    colours = {"all": "k", "particle": PHASES[1][1], "matrix": PHASES[2][1]}
    for p in found:
        e, d = histogram(h5, f"{root.name}/{p}/pdf_linear")
        ref = float(root[p].attrs.get("reference", np.nan))
        for ax in axes:
            keep = d > 0 if ax is axes[1] else np.ones_like(d, bool)
            ax.plot(centres(e, False)[keep], d[keep], "o-", ms=3, color=colours[p],
                    label=f"{p} (⟨σ_{comp}⟩ = {fmt(ref)} Pa)")
    axes[1].set_yscale("log")
    for ax, title in zip(axes, ("linear", "lin–log")):
        ax.set_xlabel(f"σ_{comp}/⟨σ_{comp}⟩ (1)")
        ax.set_ylabel("P  (probability density, 1)")
        ax.set_title(title)
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
    return f"PDF of the node stress σ_{comp}/⟨σ_{comp}⟩ per phase ({', '.join(found)}), each normalised by its own mean"


# --- particle pressures ----------------------------------------------------------------------

def pressure_phase_map(h5, summary, path):
    centre, radius, p = need(h5, "/packing/center", "/packing/radius", "/analysis/particles/pressure")
    centre, radius, p = centre[()], radius[()], p[()]
    positive = h5["/analysis/particles/positive_cluster"][()] \
        if "/analysis/particles/positive_cluster" in h5 else np.full(len(p), -1)
    dim = centre.shape[1]
    shown, section, where = np.arange(len(p)), radius, "whole sample"
    if dim == 3:
        dz = np.abs(centre[:, 2] - 0.5 * (centre[:, 2].min() + centre[:, 2].max()))
        shown = np.nonzero(dz < radius)[0]
        section = np.sqrt(np.clip(radius ** 2 - dz ** 2, 0, None))
        where = "particles cut by the mid-plane"
    classes = [("largest positive cluster", "#8b0000", (p > 0) & (positive == 0)),
               ("positive pressure", "#f4a582", (p > 0) & (positive != 0)),
               ("negative pressure", TENSILE, p < 0),
               ("no pressure (no contact)", "#d9d9d9", p == 0)]
    box_min, box_max = centre.min(0) - radius.max(), centre.max(0) + radius.max()
    scale, unit = length_scale(float(np.max(box_max[:2] - box_min[:2])))
    fig, ax = plt.subplots(figsize=(7.5, 7.5))
    handles = []
    for label, colour, sel in classes:
        idx = [i for i in shown if sel[i]]
        if idx:
            ax.add_collection(PatchCollection(
                [Circle(centre[i, :2] * scale, section[i] * scale) for i in idx],
                facecolor=colour, edgecolor="k", lw=0.3))
            handles.append(Patch(facecolor=colour, edgecolor="k", label=f"{label} ({len(idx)})"))
    plane_axes(ax, scale, unit, box_min, box_max)
    ax.legend(handles=handles, loc="upper right", fontsize=8, framealpha=0.9)
    network = summary.get("analysis", {}).get("particles", {}).get("network", "?")
    ax.set_title(f"particle-pressure phases (forces of the {network} network)")
    fig.tight_layout()
    save_figure(fig, path)
    return (f"Particle pressure phases ({where}): positive and negative pressure, the largest "
            f"positive cluster on the contact graph in dark red")


def pressure_pdf(h5, summary, path):
    group = need(h5, "/analysis/particles/pressure_distribution")
    e, d = histogram(h5, group.name + "/pdf_linear")
    ref = float(group.attrs.get("reference", np.nan))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    for ax in axes:
        keep = d > 0 if ax is axes[1] else np.ones_like(d, bool)
        ax.plot(centres(e, False)[keep], d[keep], "o-", ms=3, color="k",
                label=f"loaded particles ({int(group.attrs.get('samples', 0))}), ⟨p⟩ = {fmt(ref)} Pa")
        ax.axvline(0, color="0.6", lw=0.8)
        ax.set_xlabel("p/⟨p⟩ (1)")
        ax.set_ylabel("P  (probability density, 1)")
        ax.legend(fontsize=8)
    axes[1].set_yscale("log")
    axes[0].set_title("linear")
    axes[1].set_title("lin–log")
    fig.tight_layout()
    save_figure(fig, path)
    return f"PDF of the particle pressure p = tr σ/dim normalised by its mean ⟨p⟩ = {fmt(ref)} Pa"


# --- comparison of two networks --------------------------------------------------------------

def comparisons(h5):
    """(group name, a, b) of each /compare/<a>_<b> (the compare stage) or
    /analysis/compare/<a>_<b> (the analysis stage's Compare) holding <a>_ and <b>_normal_force."""
    if h5 is None:
        return []
    out = []
    groups = [(n, g) for root in ("/compare", "/analysis/compare") if root in h5
              for n, g in h5[root].items()]
    for name, group in groups:
        if any(name == o[0] for o in out):
            continue
        prefixes = [k[:-len("_normal_force")] for k in group if k.endswith("_normal_force")]
        for a in prefixes:
            b = name[len(a) + 1:] if name.startswith(a + "_") else None
            if b in prefixes:
                out.append((name, a, b))
                break
    return out


def compare_networks(h5, summary, path, name, a, b):
    root = "/compare" if f"/compare/{name}" in h5 else "/analysis/compare"
    fa, fb = need(h5, f"{root}/{name}/{a}_normal_force", f"{root}/{name}/{b}_normal_force")
    fa, fb = fa[()], fb[()]
    if fa.size == 0:
        raise Skip(f"no matched contacts between {a} and {b}")
    r = (summary.get("compare", {}).get(name, {}).get("normal_force_correlation") or
         summary.get("analysis", {}).get("compare", {}).get(name, {}).get("normal_force_correlation"))
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5))
    source = "stored PDFs of each whole network"
    for method, f, colour in ((a, fa, COMPRESSIVE), (b, fb, TENSILE)):
        g = f"/analysis/{method}/normal_force/pdf_linear"
        if g in h5 and f"/analysis/{b if method == a else a}/normal_force/pdf_linear" in h5:
            e, d = histogram(h5, g)
        else:
            source = "the matched contacts' compressive forces"
            c = f[f > 0]
            if c.size < 2:
                continue
            d, e = np.histogram(c / c.mean(), bins=min(40, max(4, c.size // 5)), density=True)
        keep = d > 0
        left.plot(centres(e, False)[keep], d[keep], "o-", ms=3, color=colour, label=method)
    left.set_yscale("log")
    left.set_xlabel("f_n/⟨f_n⟩ (1)")
    left.set_ylabel("P  (probability density, 1)")
    left.set_title("PDFs of the compressive normal forces")
    left.legend()
    right.scatter(fa, fb, s=8, color="k", alpha=0.6, label=f"{fa.size} matched contacts")
    span = [min(fa.min(), fb.min()), max(fa.max(), fb.max())]
    right.plot(span, span, "--", color="0.5", label="y = x")
    right.set_xlabel(f"f_n ({a}) (N)")
    right.set_ylabel(f"f_n ({b}) (N)")
    right.set_title(f"matched contacts: Pearson r = {fmt(r) if r is not None else 'n/a'}")
    right.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
    return (f"Comparison {a} against {b}: PDFs of normal forces ({source}) and matched normal "
            f"forces, Pearson r = {fmt(r) if r is not None else 'not in summary.json'}")
