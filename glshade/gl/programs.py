"""GLSL programs: one per variant key and context, compiled on first use and cached."""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from glshade.gl.brdf_texture import BRDF_TEXTURE_UNIT
from glshade.gl.glsl import program_sources
from glshade.gl.light_lists import LIGHT_LISTS_UNIT
from glshade.gl.map_textures import MAP_UNITS
from glshade.model.errors import ShaderError
from glshade.plan.lightset import LightSet, MaterialTerms, light_block
from glshade.plan.transforms import FRAMEBUFFER_FLIP, MeshTransform
from glshade.plan.variant import VariantKey

if TYPE_CHECKING:
    import moderngl


LIGHTS_BINDING = 0   # uniform-block binding point of the ``Lights`` block


class ProgramCache:
    """Compiled mesh programs of one moderngl context, keyed by :class:`VariantKey`."""

    def __init__(self, ctx):
        self._ctx = ctx
        self._programs: dict[VariantKey, moderngl.Program] = {}
        self.compile_count = 0

    def get(self, key: VariantKey):
        program = self._programs.get(key)
        if program is None:
            program = self._compile(key)
            self._programs[key] = program
        return program

    def _compile(self, key: VariantKey):
        try:
            program = self._ctx.program(**program_sources(key.prelude()))
        except Exception as exc:  # moderngl raises a generic Error with the driver log
            raise ShaderError(f"compiling the mesh program for [{key.describe()}] failed:\n"
                              f"{exc}") from None
        self.compile_count += 1
        block = program.get("Lights", None)
        if block is not None:
            block.binding = LIGHTS_BINDING
        sampler = program.get("u_brdf_table", None)
        if sampler is not None:
            sampler.value = BRDF_TEXTURE_UNIT
        lists = program.get("u_light_lists", None)
        if lists is not None:
            lists.value = LIGHT_LISTS_UNIT
        for name, unit in MAP_UNITS.items():
            map_sampler = program.get(f"u_{name}", None)
            if map_sampler is not None:
                map_sampler.value = unit
        return program

    def __len__(self) -> int:
        return len(self._programs)

    def release(self) -> None:
        for program in self._programs.values():
            program.release()
        self._programs.clear()


def uniform_values(transform: MeshTransform, material: MaterialTerms) -> dict[str, np.ndarray]:
    """The mesh program's plain uniforms, as float32 arrays in GL (column-major) order."""
    values = {
        "u_mvp": (FRAMEBUFFER_FLIP @ transform.mvp).T, "u_model_rel": transform.model_rel.T,
        "u_normal_matrix": transform.normal_matrix.T,
        "u_ke": material.ke, "u_ka": material.ka, "u_kd": material.kd, "u_ks": material.ks,
        "u_ns": np.array(material.ns), "u_Ia": material.Ia,
        "u_roughness": np.array(material.roughness), "u_ior": np.array(material.ior),
    }
    return {k: np.ascontiguousarray(v, dtype=np.float32) for k, v in values.items()}


def tile_uniforms(lists, base: int) -> dict[str, np.ndarray]:
    """The uniforms of a tiled draw: its lists' first texel and (tile size, tile columns)."""
    return {"u_tile_base": np.array(base, np.int32),
            "u_tile_grid": np.array([lists.tile, lists.cols], np.int32)}


def write_uniforms(program, values: dict[str, np.ndarray]) -> None:
    """Write ``values`` into ``program``; names the compiler removed as unused are skipped."""
    for name, array in values.items():
        uniform = program.get(name, None)
        if uniform is not None:
            uniform.write(array.tobytes())


def uniform_writes(program, values: dict[str, np.ndarray]) -> tuple[tuple[Any, bytes], ...]:
    """``values`` as (uniform, bytes) pairs for :func:`write_prepared`, computed once per
    prepared draw (names the compiler removed as unused are dropped)."""
    pairs = ((program.get(name, None), array) for name, array in values.items())
    return tuple((u, array.tobytes()) for u, array in pairs if u is not None)


def write_prepared(writes: tuple[tuple[Any, bytes], ...]) -> None:
    """Write the pairs of :func:`uniform_writes` (what :func:`write_uniforms` writes)."""
    for uniform, data in writes:
        uniform.write(data)


class LightBuffer:
    """The uniform buffer behind the ``Lights`` block, grown as needed and reused."""

    def __init__(self, ctx):
        self._ctx = ctx
        self._buffer = None
        self._held = b""        # the bytes the buffer holds from its start

    def bind(self, lights: LightSet) -> None:
        """Upload ``lights`` and bind the buffer to the block's binding point."""
        self.bind_bytes(light_block(lights).tobytes())

    def bind_bytes(self, data: bytes) -> None:
        """Upload a packed ``Lights`` block (see lightset.light_block) and bind it."""
        if not data:
            return
        if self._buffer is None or self._buffer.size < len(data):
            if self._buffer is not None:
                self._buffer.release()
            self._buffer = self._ctx.buffer(reserve=max(len(data), 4096))
            self._held = b""
        if data is not self._held and data != self._held:   # a repeated frame: no upload
            self._buffer.write(data)
            self._held = data
        self._buffer.bind_to_uniform_block(LIGHTS_BINDING)

    @property
    def object_count(self) -> int:
        return int(self._buffer is not None)

    def release(self) -> None:
        if self._buffer is not None:
            self._buffer.release()
            self._buffer = None
