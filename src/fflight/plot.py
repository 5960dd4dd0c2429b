r"""``fflight plot``: the equation's factors as curves, for one scene.

Per light, att_i = 1/(k_0i + k_1i·d + k_2i·d²) against the distance d, and
spot_i = x^s_rli (x = cos θ, θ the angle from the spot axis) against θ with the cutoff
c_rli marked; then the specular lobe (n⊙ĥ)^s_rm for each shininess value in the scene,
against the angle between n and ĥ, with Phong's (R⊙VP_e)^s_rm (not GL) beside it.

Every curve is the float64 reference's own output (:func:`fflight.lighting.shade_reference`
at vertices placed for the purpose), not a second formula; :func:`plot_data` returns the
arrays and :func:`plot` draws them (matplotlib, Agg).
"""

from __future__ import annotations

import argparse
import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

from .lighting import shade_reference
from .lighting.degenerate import normalize
from .state import Light, Lighting, Material

__all__ = ["LightCurves", "Lobe", "PlotData", "plot_data", "plot", "add_arguments", "cli_plot"]


@dataclass(frozen=True)
class LightCurves:
    """One light's curves.  ``distance`` (n,) and ``att`` (n,); ``angle`` (m,) degrees from
    the spot axis and ``spot`` (m,); ``object_distances`` from the light to each object's
    origin (positional lights only)."""

    index: int
    positional: bool
    is_spot: bool
    k: tuple[float, float, float]
    cutoff: float
    exponent: float
    distance: np.ndarray
    att: np.ndarray
    angle: np.ndarray
    spot: np.ndarray
    object_distances: np.ndarray


@dataclass(frozen=True)
class Lobe:
    """The specular factor for one shininess s_rm against ``angle`` (degrees) between n and
    ĥ (light and eye along +z, the normal tilted): ``blinn`` = (n⊙ĥ)^s_rm (GL), ``phong`` =
    (R⊙VP_e)^s_rm at the same geometry (not GL).  ``objects``: the objects using it."""

    shininess: float
    angle: np.ndarray
    blinn: np.ndarray
    phong: np.ndarray
    objects: tuple[int, ...]


@dataclass(frozen=True)
class PlotData:
    lights: tuple[LightCurves, ...]
    lobes: tuple[Lobe, ...]
    name: str = "scene"


def _alone(light: Light, material: Optional[Material] = None) -> Lighting:
    return Lighting(lights=[dataclasses.replace(light, enabled=True)], material=material or Material())


def _light_curves(light: Light, index: int, centres: np.ndarray, samples: int) -> LightCurves:
    P = np.asarray(light.position, np.float64)
    positional = bool(P[3] != 0.0)
    dist = np.linalg.norm(centres - P[:3] / P[3], axis=1) if positional and len(centres) else np.zeros(0)
    far = max(float(dist.max()) * 1.5 if dist.size else 0.0, 10.0)
    d = np.linspace(0.0, far, samples)
    axis = normalize(np.asarray(light.spot_direction, np.float64))
    if not axis.any():
        axis = np.array([0.0, 0.0, -1.0])
    # att: vertices at distance d from the light, along its axis (directional: anywhere)
    V = (P[:3] / P[3] if positional else np.zeros(3)) + d[:, None] * axis
    n = np.broadcast_to(-axis, V.shape)
    flat = dataclasses.replace(light, spot_cutoff=180.0)
    att = shade_reference(_alone(flat), np.c_[V, np.ones(samples)], n, terms=True).terms.att[0]
    # spot: the same cone placed at the origin, vertices at angle θ from its axis
    cutoff = light.spot_cutoff
    top = 90.0 if cutoff == 180.0 else min(90.0, max(2.0 * cutoff, cutoff + 20.0))
    theta = np.linspace(0.0, top, samples)
    side = normalize(np.cross(axis, [0.0, 1.0, 0.0] if abs(axis[1]) < 0.9 else [1.0, 0.0, 0.0]))
    t = np.radians(theta)[:, None]
    Vs = np.cos(t) * axis + np.sin(t) * side
    placed = dataclasses.replace(light, position=(0.0, 0.0, 0.0, 1.0), constant_attenuation=1.0,
                                 linear_attenuation=0.0, quadratic_attenuation=0.0)
    spot = shade_reference(_alone(placed), np.c_[Vs, np.ones(samples)], -Vs, terms=True).terms.spot[0]
    return LightCurves(index=index, positional=positional, is_spot=cutoff != 180.0,
                       k=(light.constant_attenuation, light.linear_attenuation, light.quadratic_attenuation),
                       cutoff=cutoff, exponent=light.spot_exponent, distance=d, att=att, angle=theta, spot=spot,
                       object_distances=dist)


def _lobe(s_rm: float, objects, samples: int) -> Lobe:
    theta = np.linspace(0.0, 90.0, samples)
    t = np.radians(theta)
    normals = np.c_[np.sin(t), np.zeros(samples), np.cos(t)]
    V = np.tile([0.0, 0.0, -1.0, 1.0], (samples, 1))
    lighting = _alone(Light(position=(0.0, 0.0, 1.0, 0.0)), Material(shininess=s_rm))
    blinn = shade_reference(lighting, V, normals, terms=True).terms.spec[0]
    phong = shade_reference(lighting, V, normals, terms=True, specular="phong").terms.spec[0]
    return Lobe(shininess=s_rm, angle=theta, blinn=blinn, phong=phong, objects=tuple(objects))


def plot_data(scene, *, samples: int = 256) -> PlotData:
    """The curves of every enabled light and every shininess of ``scene``, in eye space."""
    from .transform import place_lights
    view = scene.camera.view_matrix()
    lighting = place_lights(scene.lighting(0), view)
    centres = np.array([(view @ o.model_matrix() @ [0.0, 0.0, 0.0, 1.0])[:3] for o in scene.objects]).reshape(-1, 3)
    lights = tuple(_light_curves(light, i, centres, samples)
                   for i, light in enumerate(lighting.lights) if light.enabled)
    users: dict[float, list[int]] = {}
    for k, o in enumerate(scene.objects or [None]):
        for m in ((o.material, o.back_material) if o is not None else (Material(), None)):
            if m is not None and k not in users.setdefault(m.shininess, []):
                users[m.shininess].append(k)
    lobes = tuple(_lobe(s, users[s], samples) for s in sorted(users))
    return PlotData(lights=lights, lobes=lobes, name=scene.name)


def _varies(c: LightCurves) -> tuple[bool, bool]:
    """Whether att_i and spot_i are worth a curve (they are not constant)."""
    return c.positional and (c.k[1] > 0 or c.k[2] > 0), c.is_spot


def _constant_note(c: LightCurves) -> str:
    i = c.index
    att = (rf"$att_{{{i}}} = 1$ (directional)" if not c.positional else
           rf"$att_{{{i}}} = 1/k_0$ = {1 / c.k[0]:.3g} at every distance" if c.k[0] > 0 else
           rf"$att_{{{i}}}$: all $k = 0$")
    return att if c.is_spot else att + rf", $spot_{{{i}}} = 1$ ($c_{{rl}} = 180$)"


def _draw_att(a, c: LightCurves, color) -> None:
    i = c.index
    a.plot(c.distance, c.att, color=color, lw=2, gid=f"att{i}")
    if c.object_distances.size:
        a.plot(c.object_distances, np.interp(c.object_distances, c.distance, c.att), "v", color="0.25",
               ms=6, label="the objects' origins")
        a.legend(loc="upper right", fontsize=8, frameon=False)
    k0, k1, k2 = (f"{x:g}" for x in c.k)
    a.set(title=rf"light {i}: $att_{{{i}}} = 1/(k_0 + k_1 d + k_2 d^2)$, $k$ = ({k0}, {k1}, {k2})",
          xlabel=r"$d$, distance from the light (eye units)", ylabel=rf"$att_{{{i}}}$",
          xlim=(0, c.distance[-1]), ylim=(0, max(1.05, float(c.att.max()) * 1.05)))


def _draw_spot(b, c: LightCurves, color) -> None:
    i = c.index
    t = np.radians(c.angle)
    b.plot(c.angle, np.cos(t) ** c.exponent, ":", color="0.55", lw=1.2, label=r"$x^{s_{rl}}$ without the cutoff")
    b.axvspan(c.cutoff, c.angle[-1], color="0.88", label=r"outside the cone: $spot = 0$")
    b.axvline(c.cutoff, color="crimson", ls="--", lw=1.2, label=rf"$c_{{rl}}$ = {c.cutoff:g}°")
    b.plot(c.angle, c.spot, color=color, lw=2, gid=f"spot{i}")
    b.legend(loc="upper right", fontsize=8, frameon=False)
    b.set(title=rf"light {i}: $spot_{{{i}}} = x^{{s_{{rl}}}}$, $x = \cos\theta$, $s_{{rl}}$ = {c.exponent:g}",
          xlabel=r"$\theta$, angle from the spot axis $\hat s_{dl}$ (degrees)", ylabel=rf"$spot_{{{i}}}$",
          xlim=(0, c.angle[-1]), ylim=(0, 1.05))


def _note(ax, text: str) -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", fontsize=10, color="0.3", transform=ax.transAxes, wrap=True)
    ax.set_axis_off()


def plot(scene, output=None, *, dpi: int = 100, samples: int = 256):
    """Draw :func:`plot_data`'s curves; write a PNG to ``output`` when given.  Returns the
    matplotlib Figure.  A light's att_i and spot_i get a curve where they vary (att_i for a
    positional light with k_1 or k_2 > 0, spot_i for a spotlight); constant ones are said
    in words.  Each curve's Line2D has a gid: ``att<i>``, ``spot<i>``, ``blinn<s_rm>``,
    ``phong<s_rm>``."""
    import matplotlib
    from matplotlib.figure import Figure
    data = plot_data(scene, samples=samples)
    drawn = [c for c in data.lights if any(_varies(c))]
    plain = [c for c in data.lights if not any(_varies(c))]
    rows = len(drawn) + 1
    fig = Figure(figsize=(11, 3.0 * len(drawn) + 3.6), dpi=dpi, layout="constrained")
    gs = fig.add_gridspec(rows, 2, height_ratios=[1.0] * len(drawn) + [1.25])
    colors = matplotlib.colormaps["tab10"].colors
    for r, c in enumerate(drawn):
        color = colors[c.index % 10]
        att, spot = _varies(c)
        a, b = fig.add_subplot(gs[r, 0]), fig.add_subplot(gs[r, 1])
        _draw_att(a, c, color) if att else _note(a, f"light {c.index}: " + _constant_note(c).split(", $spot")[0])
        _draw_spot(b, c, color) if spot else _note(b, rf"light {c.index}: $c_{{rl}} = 180$, not a spotlight: "
                                                      rf"$spot_{{{c.index}}} = 1$")
        for ax in (a, b):
            ax.title.set_fontsize(10)
            ax.grid(alpha=0.3)
    a = fig.add_subplot(gs[-1, 0])
    polar = fig.add_subplot(gs[-1, 1], projection="polar")
    for j, lobe in enumerate(data.lobes):
        col = colors[j % 10]
        who = ", ".join(f"{k}" for k in lobe.objects)
        a.plot(lobe.angle, lobe.blinn, color=col, lw=2, gid=f"blinn{lobe.shininess:g}",
               label=rf"$s_{{rm}}$ = {lobe.shininess:g}  (object{'s' if len(lobe.objects) > 1 else ''} {who})")
        a.plot(lobe.angle, lobe.phong, color=col, lw=1, ls="--", gid=f"phong{lobe.shininess:g}")
        t = np.radians(lobe.angle)
        polar.plot(np.concatenate([-t[::-1], t]), np.concatenate([lobe.blinn[::-1], lobe.blinn]), color=col, lw=1.5)
    a.plot([], [], color="0.3", ls="--", lw=1, label=r"dashed: Phong's $(R\odot VP_e)^{s_{rm}}$, not GL")
    a.set(title=r"specular lobe $(n\odot\hat h)^{s_{rm}}$ (Blinn, GL); light and eye along $+z$, $n$ tilted",
          xlabel=r"angle between $n$ and $\hat h$ (degrees)", ylabel=r"$(n\odot\hat h)^{s_{rm}}$",
          xlim=(0, 90), ylim=(0, 1.05))
    a.title.set_fontsize(10)
    a.legend(fontsize=8, frameon=False)
    a.grid(alpha=0.3)
    polar.set_theta_zero_location("N")
    polar.set_thetamin(-90)
    polar.set_thetamax(90)
    polar.set_yticklabels([])
    polar.set_title(r"the same lobes around $\hat h$ (polar, Blinn)", fontsize=10)
    title = f"{data.name}: the factors of the lighting equation"
    if plain:
        title += "\n" + ";  ".join(f"light {c.index}: " + _constant_note(c) for c in plain)
    fig.suptitle(title, fontsize=11)
    if output is not None:
        import io

        from .output.files import atomic_write_bytes
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi)
        atomic_write_bytes(Path(output), buf.getvalue())
    return fig


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", nargs="?", help="a scene file (TOML or JSON); default: the demo scene")
    p.add_argument("-o", "--output", help="the PNG to write (default: <scene name>-plot.png here)")
    p.add_argument("--dpi", type=int, default=100, help="dots per inch (default 100)")


def cli_plot(args: argparse.Namespace) -> int:
    from .scene import demo_scene, load_scene
    scene = load_scene(args.scene) if args.scene else demo_scene()
    out: Optional[str] = args.output or f"{scene.name}-plot.png"
    if not 10 <= args.dpi <= 600:
        raise ValueError(f"plot: --dpi {args.dpi}: allowed range is [10, 600]")
    plot(scene, out, dpi=args.dpi)
    print(f"wrote {out}")
    return 0
