"""The GL backend: a renderer owning one EGL context, its programs, uploads and target.

Each frame: pick a program per mesh by variant key (compiled once), bind the mesh's cached
buffers, write float64-composed uniforms as float32, draw, read back float colour.
"""
from __future__ import annotations

import threading
import time
import weakref
from functools import partial
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from glshade.frame import CoverageFromAlpha, DepthFromWindow, Frame
from glshade.gl import clip_control
from glshade.gl.brdf_texture import BRDF_TEXTURE_UNIT, BrdfTextures
from glshade.gl.context import GLContext
from glshade.gl.light_lists import LightListTexture
from glshade.gl.map_textures import MapTextures
from glshade.gl.programs import (
    LightBuffer,
    ProgramCache,
    tile_uniforms,
    uniform_values,
    uniform_writes,
    write_prepared,
)
from glshade.gl.target import RenderTarget, target_format, window_depth_from_native
from glshade.gl.upload import MeshBuffers, face_orders
from glshade.model.camera import DEPTH_MODES
from glshade.model.errors import ClosedError, SceneError
from glshade.model.limits import (
    DEFAULT_MAX_PIXELS,
    DEFAULT_MAX_TRIANGLES,
    LimitError,
    Limits,
    check_memory,
    frame_bytes,
    gb,
)
from glshade.model.scene import Scene
from glshade.model.validate import check_size, choice
from glshade.plan.culling import LIGHT_THRESHOLD_LEVELS
from glshade.plan.diagnose import warn_empty
from glshade.plan.draws import DrawPlan, plan_draws
from glshade.plan.lightset import light_block, material_terms
from glshade.plan.options import RenderOptions
from glshade.plan.transforms import view_depth_from_window
from glshade.typing import CullMode, ShadingChoice


class PreparedDraw(NamedTuple):
    """One draw as a repeated frame of the same scene replays it."""

    program: Any                   # moderngl.Program of the draw's variant key
    uniforms: tuple[tuple[Any, bytes], ...]  # (uniform, value bytes) written before the draw
    light_bytes: bytes             # the packed light block (std140)
    cull: str                      # "none" | "back" | "front"
    vertex_array: Any              # moderngl.VertexArray over the mesh's cached buffers
    brdf_texture: Any | None       # the tabulated BRDF's texture, or None
    maps: tuple = ()               # (texture unit, moderngl texture) of each material map


class _CachedFrame(NamedTuple):
    """The previous frame's scene, plan key, plan and prepared draws (reused while equal)."""

    scene: Scene
    plan_key: tuple[Any, ...]
    plan: DrawPlan
    prepared: tuple[PreparedDraw, ...]


def _eye_depth(native: np.ndarray, camera) -> np.ndarray:
    """Eye depth (H, W) float64 from the depth buffer's native readback (converted on first
    use of ``frame.depth``: the readback is all a frame asked for depth pays)."""
    return view_depth_from_window(window_depth_from_native(native), camera)


def check_samples(samples, max_samples: int) -> int:
    """``samples`` if it is a sample count every GL device allocates -- a power of two up
    to ``max_samples`` (GL_MAX_SAMPLES) -- else SceneError listing the counts that work."""
    counts = [1 << k for k in range(max(int(max_samples), 1).bit_length())]
    if isinstance(samples, bool) or not isinstance(samples, int) or samples not in counts:
        listed = ", ".join(map(str, counts[:-1])) + (" or " if len(counts) > 1 else "") + \
            str(counts[-1])
        raise SceneError(f"samples: use {listed} (MSAA takes powers of two up to this device's "
                         f"GL_MAX_SAMPLES, {max_samples}), got {samples!r}")
    return samples


class Renderer:
    """Headless GL renderer.

    Use ``with Renderer(...) as r`` or call :meth:`close`; meshes are uploaded on first use and
    reused while they are alive.

    Threads: an EGL context is current in at most one thread at a time, so each call makes
    this renderer's context current in the calling thread for its duration only, under
    :attr:`lock` (an RLock).  One Renderer may therefore be shared by threads (its calls run
    one at a time), and renderers in different threads run side by side.  Direct moderngl
    use goes inside ``with renderer.lock, renderer.ctx:``.

    Parameters
    ----------
    size : (width, height) or int
        Image size in pixels (N means N x N), within the device's texture and viewport
        limits.
    device : int or None
        EGL device index; None: the default device.
    samples : int
        MSAA sample count, a power of two up to the device's GL_MAX_SAMPLES; 1 (default) for
        aliased, pixel-exact output.
    max_pixels, max_triangles : int
        The budgets of :class:`glshade.model.limits.Limits` (0: none), checked with the memory
        the target needs before any GL allocation.

    Attributes
    ----------
    size : (int, int)
        (width, height) in pixels.
    samples : int
        The MSAA sample count.
    lock : threading.RLock
        Held by every call that uses the context.
    limits : Limits
        The pixel and triangle budgets.
    max_size : int
        The largest width or height this device renders, in pixels.
    programs : ProgramCache
        The compiled GL programs, one per :class:`VariantKey`.

    Raises
    ------
    SceneError
        A bad ``size`` or ``samples`` (the message lists the counts that work).
    LimitError
        A size, or the memory its target needs, over a budget.
    EGLError
        No headless GL context could be created.
    """

    def __init__(self, size=(512, 512), device: int | None = None, samples: int = 1, *,
                 max_pixels: int = DEFAULT_MAX_PIXELS,
                 max_triangles: int = DEFAULT_MAX_TRIANGLES):
        self.lock = threading.RLock()
        self._meshes: dict[int, tuple[weakref.ref, MeshBuffers]] = {}
        self.limits = Limits(max_pixels=max_pixels, max_triangles=max_triangles)
        size = check_size(size)  # before any GL call; the device's own limit is checked below
        self.limits.check_size(size)
        check_memory(size, 1, samples if isinstance(samples, int) else 1)
        self._gl = GLContext(device)
        ctx = self._gl.ctx
        self.max_size = min(ctx.info["GL_MAX_TEXTURE_SIZE"], *ctx.info["GL_MAX_VIEWPORT_DIMS"])
        self.size = check_size(size, self.max_size)
        try:
            self.samples = check_samples(samples, ctx.info.get("GL_MAX_SAMPLES", 1))
        except SceneError:
            self.close()
            raise
        self.programs = ProgramCache(ctx)
        self._light_buffer = LightBuffer(ctx)
        self._brdf_textures = BrdfTextures(ctx)
        self._map_textures = MapTextures(ctx)
        self.light_lists = LightListTexture(ctx)
        self._last: _CachedFrame | None = None   # the previous frame's plan and draws
        self._targets: dict[tuple, RenderTarget] = {}  # per (colour format, depth mode)
        with ctx:  # creating left the context current in this thread; entering and leaving it
            # once releases it, so any thread can make it current for its own calls (moderngl 5
            # queries have no release(): the context's release frees this one)
            self._samples_passed = ctx.query(samples=True)

    def _target_error(self, exc, fmt: str) -> LimitError:
        w, h = self.size
        need = gb(frame_bytes(self.size, self.samples))
        name = {"f4": "RGBA32F", "u1": "RGBA8", "srgb8": "SRGB8_ALPHA8"}[fmt]
        return LimitError(f"size: the GL device ({self.info['GL_RENDERER']}) cannot allocate a "
                          f"{w}x{h} {name} target with {self.samples} sample(s) ({need} to "
                          f"render; GL says: {exc}); use a smaller size or fewer samples")

    @property
    def info(self) -> dict:
        """GL renderer, vendor, version and EGL device actually used (a new dict each time)."""
        return dict(self._gl.info)

    @property
    def ctx(self):
        """The moderngl.Context.  GL calls go to the *current* context: wrap direct moderngl
        use in ``with renderer.ctx:`` when more than one renderer exists."""
        return self._gl.ctx

    def render(self, scene: Scene | str | Path, shading: ShadingChoice = "phong", *,
               depth: bool = False, cull: CullMode = "auto", specialize: bool = True,
               light_threshold: float = LIGHT_THRESHOLD_LEVELS, max_error: float = 1.0,
               dtype: str = "float32", srgb: bool = False, light_lists: str = "auto",
               options: RenderOptions | None = None) -> Frame:
        """Draw ``scene`` at this renderer's size and return a :class:`Frame`.

        The keywords are the fields of :class:`glshade.RenderOptions` (documented there), in short
        below; ``options``, a RenderOptions, gives them all at once (then the other keywords are
        ignored).

        Parameters
        ----------
        scene : Scene, str or Path
            A :class:`Scene`, a scene file path read with :func:`glshade.load_scene`, or a mesh file
            path in the default studio of glshade.io.studio.
        shading : {"phong", "gouraud", "flat", "auto", "adaptive"}
            Where lighting runs.
        depth : bool
            Also read the depth buffer (24-bit, or float32 for a camera with
            ``depth="reversed"``).
        cull : {"auto", "none", "back", "front"}
            Face culling; changes what is drawn.
        specialize : bool
            False draws with the general program; changes what is drawn.
        light_threshold : float
            8-bit levels below which a light is dropped for a mesh; changes what is drawn.
        max_error : float
            The budget in 8-bit levels of ``shading="auto"`` / ``"adaptive"``.
        dtype : {"float32", "uint8"}
            "uint8" renders into an RGBA8 target, equal to ``to_uint8()`` of the float frame.
        srgb : bool
            With dtype "uint8": sRGB-encode on write.
        light_lists : {"auto", "tiled", "all"}
            Per-tile light lists for fragment-lit draws; changes what is drawn.
        options : RenderOptions or None
            All of the above at once.

        Returns
        -------
        Frame
            (H, W, 3) colour, (H, W) coverage and, with ``depth``, (H, W) eye-space depth.

        Raises
        ------
        ClipControlError
            A camera with ``depth="reversed"`` where GL lacks clip control.
        SceneError
            ``scene`` is not a Scene or a readable file, or an option is invalid.
        LimitError
            More triangles than ``max_triangles``.
        """
        if options is None:
            options = RenderOptions(shading=shading, depth=depth, cull=cull,
                                    specialize=specialize, light_threshold=light_threshold,
                                    max_error=max_error, dtype=dtype, srgb=srgb,
                                    light_lists=light_lists)
        with self.lock:  # the cached plan and the context are this renderer's alone
            return self._render_locked(scene, options)

    def _render_locked(self, scene: Scene | str | Path, options: RenderOptions) -> Frame:
        ctx = self._gl.ctx
        if isinstance(scene, (str, Path)):
            from glshade.io.studio import load_input  # trimesh loads only for files

            scene = load_input(scene, self.size).scene   # a fitted camera frames this size
        if not isinstance(scene, Scene):
            raise SceneError(f"scene: expected a glshade.Scene, got {type(scene).__name__}")
        scene = scene.framed(self.size)   # a Scene without a camera: fitted to this aspect
        fmt = target_format(options.dtype, options.srgb)
        if scene.camera.depth == "reversed":
            clip_control.require_clip_control(ctx)   # before any GL work for this frame
        self.limits.check_triangles(sum(m.triangle_count for m in scene.meshes))
        with ctx:  # make this renderer's context current (several may exist), then restore
            last = self._last
            if last is None or last.scene != scene or last.plan_key != options.plan_key:
                self._last = None            # let the previous scene's meshes go first
                plan = plan_draws(scene, self.size, options)
                last = self._last = _CachedFrame(scene, options.plan_key, plan,
                                                 self._prepare(scene, plan))
            return self._render(ctx, scene, last, options,
                                self._target(fmt, scene.camera.depth))

    def _prepare(self, scene: Scene, plan: DrawPlan) -> tuple[PreparedDraw, ...]:
        """What a repeated frame of the same scene needs per draw, computed once (tiled
        draws' light lists are uploaded here, once per plan)."""
        prepared = []
        tiled = [d.tiles for d in plan.draws if d.tiles is not None]
        bases = iter(self.light_lists.upload(tiled))
        for draw, order in zip(plan.draws, face_orders(plan.draws), strict=True):
            program = self.programs.get(draw.key)
            values = uniform_values(draw.transform,
                                    material_terms(draw.mesh.material, scene.ambient))
            if draw.tiles is not None:
                values.update(tile_uniforms(draw.tiles, next(bases)))
            vao = self._buffers(draw.mesh).vertex_array(draw.mesh, program, draw.key,
                                                        order)
            texture = self._brdf_textures.get(draw.mesh.material.brdf) \
                if draw.key.brdf_table else None
            maps = self._map_textures.bound(draw.mesh.material) if draw.key.textured else ()
            prepared.append(PreparedDraw(program, uniform_writes(program, values),
                                         light_block(draw.lights).tobytes(),
                                         draw.cull, vao, texture, maps))
        return tuple(prepared)

    def _target(self, fmt: str, depth: str = "standard") -> RenderTarget:
        """The target of colour format ``fmt`` and camera depth mode ``depth``, allocated on
        first use; a device that cannot allocate it (llvmpipe: no 16384x8192 RGBA32F texture)
        gives a LimitError naming size."""
        import moderngl  # here, not at the top: without it GLContext raises EGLError first

        target = self._targets.get((fmt, depth))
        if target is None:
            try:
                target = RenderTarget(self._gl.ctx, self.size, self.samples, fmt, depth)
            except moderngl.Error as exc:
                raise self._target_error(exc, fmt) from None
            self._targets[(fmt, depth)] = target
        return target

    def depth_report(self, depth: str = "reversed", dtype: str = "float32") -> dict:
        """What GL reports for the depth set-up of a frame whose camera has depth mode ``depth``.

        The same calls a frame makes, undone afterwards.

        Parameters
        ----------
        depth : {"reversed", "standard"}
            The camera's depth mode.
        dtype : {"float32", "uint8"}
            The colour format of the target.

        Returns
        -------
        dict
            ``clip_depth_mode`` ("ZERO_TO_ONE" / "NEGATIVE_ONE_TO_ONE"), ``depth_func`` (GL enum,
            int), ``formats`` (GL internal formats of the depth texture and, with MSAA, the depth
            renderbuffer).

        Raises
        ------
        ClipControlError
            ``depth="reversed"`` where GL lacks clip control.
        """
        choice(depth, "depth", DEPTH_MODES)
        with self.lock, self._gl.ctx as ctx:
            if depth == "reversed":
                clip_control.require_clip_control(ctx)
            target = self._target(target_format(dtype, False), depth)
            with clip_control.depth_test(ctx, depth == "reversed"):
                mode = clip_control.get_integer(clip_control.GL_CLIP_DEPTH_MODE)
                func = clip_control.get_integer(clip_control.GL_DEPTH_FUNC)
            return {"clip_depth_mode": "ZERO_TO_ONE" if mode == clip_control.GL_ZERO_TO_ONE
                    else "NEGATIVE_ONE_TO_ONE", "depth_func": func,
                    "formats": target.depth_formats()}

    def _render(self, ctx: Any, scene: Scene, cached: _CachedFrame, options: RenderOptions,
                target: RenderTarget) -> Frame:
        plan = cached.plan
        t0 = time.perf_counter()
        target.begin(scene.background)
        ctx.front_face = "cw"  # counter-clockwise in the image: the framebuffer is flipped
        with clip_control.depth_test(ctx, target.depth == "reversed"), self._samples_passed:
            self._draw_meshes(cached.prepared)
        keys = tuple(draw.key for draw in plan.draws)
        target.finish()
        ctx.finish()
        if not self._samples_passed.samples:   # an occlusion query: cheaper than a mask pass
            warn_empty(scene, plan, self.size)
        t1 = time.perf_counter()
        rgba = target.read_color()
        # color is a view of the RGB channels (no copy); the array it views also holds alpha
        # covered: more than half the samples.  Resolved uint8 alpha is round(255 k / n): the
        # float path's k/n > 0.5 is alpha > 128 (k/n = 1/2 gives 127.5, stored as 127 or 128)
        half = 0.5 if rgba.dtype == np.float32 else 128
        frame = Frame(color=rgba[..., :3], mask=CoverageFromAlpha(rgba[..., 3], half),
                      shading=options.shading, backend="gl", keys=keys, culling=plan.culling,
                      choices=plan.choices, split=plan.split, srgb=target.fmt == "srgb8",
                      light_lists=plan.light_lists)
        t2 = time.perf_counter()
        if options.depth:  # read now (the next frame overwrites it), convert on first use
            frame.depth = DepthFromWindow(target.read_depth_native(),
                                          partial(_eye_depth, camera=scene.camera))
        frame.timings = {"draw_ms": 1e3 * (t1 - t0), "readback_ms": 1e3 * (t2 - t1),
                         "depth_ms": 1e3 * (time.perf_counter() - t2)}
        return frame

    def _draw_meshes(self, prepared: tuple[PreparedDraw, ...]) -> None:
        ctx = self._gl.ctx
        self.light_lists.use()
        for draw in prepared:
            write_prepared(draw.uniforms)
            if draw.brdf_texture is not None:
                draw.brdf_texture.use(BRDF_TEXTURE_UNIT)
            for unit, map_texture in draw.maps:
                map_texture.use(unit)
            self._light_buffer.bind_bytes(draw.light_bytes)
            if draw.cull == "none":
                ctx.disable(ctx.CULL_FACE)
            else:
                ctx.enable(ctx.CULL_FACE)
                ctx.cull_face = draw.cull
            draw.vertex_array.render()

    def _buffers(self, mesh) -> MeshBuffers:
        """Cached GPU buffers of ``mesh``; buffers of meshes that no longer exist are freed."""
        for mid in [k for k, (ref, _) in self._meshes.items() if ref() is None]:
            self._meshes.pop(mid)[1].release()
        entry = self._meshes.get(id(mesh))
        if entry is None or entry[0]() is not mesh:
            entry = (weakref.ref(mesh), MeshBuffers(self._gl.ctx))
            self._meshes[id(mesh)] = entry
        return entry[1]

    @property
    def uploaded_meshes(self) -> int:
        """Meshes whose GPU buffers this renderer holds."""
        return len(self._meshes)

    def gl_objects(self) -> int:
        """GL objects this renderer holds: programs, buffers, vertex arrays, framebuffer parts.

        Returns
        -------
        int
            The count (0 after :meth:`close`).
        """
        if self.closed:
            return 0
        return (len(self.programs) + self._light_buffer.object_count
                + sum(t.object_count for t in self._targets.values())
                + self._brdf_textures.object_count + self.light_lists.object_count
                + self._map_textures.object_count
                + sum(buffers.object_count for _, buffers in self._meshes.values()))

    @property
    def closed(self) -> bool:
        """True after :meth:`close`."""
        return self._gl.closed

    def close(self) -> None:
        """Free every GL object and the context; calling it again does nothing."""
        with self.lock:
            self._close_locked()

    def _close_locked(self) -> None:
        if self._gl.closed:
            return
        self._last = None
        with self._gl.ctx:
            for _, buffers in self._meshes.values():
                buffers.release()
            self._meshes.clear()
            if hasattr(self, "programs"):
                self.programs.release()
                self._light_buffer.release()
                self._brdf_textures.release()
                self._map_textures.release()
                self.light_lists.release()
            for target in getattr(self, "_targets", {}).values():
                target.release()
        self._gl.close()

    def __enter__(self) -> Renderer:
        if self.closed:
            raise ClosedError("this Renderer is closed; create a new one")
        return self

    def __exit__(self, *exc) -> None:
        self.close()
