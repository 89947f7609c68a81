"""The floor for ``glshade bench speed``: raw moderngl drawing the same mesh with a hand-written
Phong shader (one attenuated point light, R.V specular) and reading back an RGBA32F (dtype
"f4") or RGBA8 ("f1") target, optionally through an MSAA framebuffer -- no glshade code on the
frame path."""
from __future__ import annotations

import numpy as np

VERT = """#version 330 core
uniform mat4 mvp; uniform mat4 model;
in vec3 in_position; in vec3 in_normal;
out vec3 p; out vec3 n;
void main() { gl_Position = mvp * vec4(in_position, 1.0);
              p = (model * vec4(in_position, 1.0)).xyz; n = normalize(in_normal); }
"""
FRAG = """#version 330 core
uniform vec3 light; uniform vec3 att; uniform vec3 ka; uniform vec3 kd; uniform vec3 ks;
uniform float ns;
in vec3 p; in vec3 n; out vec4 color;
void main() {
    vec3 N = normalize(n); vec3 V = normalize(-p); vec3 Lv = light - p; float d = length(Lv);
    vec3 L = Lv / d; float nl = dot(N, L);
    float s = nl > 0.0 ? pow(max(dot(2.0 * nl * N - L, V), 0.0), ns) : 0.0;
    color = vec4(ka + (kd * max(nl, 0.0) + ks * s) / (att.x + att.y * d + att.z * d * d), 1.0);
}
"""


class RawPhong:
    """Draws one mesh of a glshade Scene (first mesh, first point light) with plain moderngl."""

    def __init__(self, ctx, scene, size, dtype: str = "f4", samples: int = 1):
        mesh = scene.meshes[0]
        self.ctx, self.size = ctx, size
        self.prog = ctx.program(vertex_shader=VERT, fragment_shader=FRAG)
        self.set_view(scene)
        f4 = lambda a: np.ascontiguousarray(a, np.float32).tobytes()
        self.vbo = [ctx.buffer(f4(mesh.positions - mesh.origin)), ctx.buffer(f4(mesh.normals))]
        self.ibo = ctx.buffer(np.ascontiguousarray(mesh.faces, np.int32).tobytes())
        self.vao = ctx.vertex_array(self.prog, [(self.vbo[0], "3f", "in_position"),
                                                (self.vbo[1], "3f", "in_normal")],
                                    index_buffer=self.ibo, index_element_size=4)
        self.dtype = dtype
        self.color = ctx.texture(size, 4, dtype=dtype)
        self.depth = ctx.depth_texture(size)
        self.fbo = ctx.framebuffer([self.color], self.depth)
        self.draw_fbo, self.extra = self.fbo, []
        if samples > 1:
            self.extra = [ctx.renderbuffer(size, 4, samples=samples, dtype=dtype),
                          ctx.depth_renderbuffer(size, samples=samples)]
            self.draw_fbo = ctx.framebuffer([self.extra[0]], self.extra[1])
            self.extra.append(self.draw_fbo)
        self.out = np.empty((size[1], size[0], 4), np.float32 if dtype == "f4" else np.uint8)

    def set_view(self, scene) -> None:
        """Write the uniforms of ``scene`` (its camera, first mesh's material, first point
        light); the mesh uploaded stays."""
        from glshade.plan.lightset import material_terms, pack_lights
        from glshade.plan.transforms import mesh_transform

        mesh = scene.meshes[0]
        tr = mesh_transform(mesh, scene.camera, self.size[0] / self.size[1])
        m, lights = material_terms(mesh.material, scene.ambient), pack_lights(scene)
        values = {"mvp": tr.mvp.T, "model": tr.model_rel.T, "light": lights.point_pos[0],
                  "att": lights.point_att[0], "ka": m.ka * m.Ia, "kd": m.kd * lights.point_I[0],
                  "ks": m.ks * lights.point_I[0], "ns": np.array(m.ns)}
        for name, value in values.items():
            self.prog[name].write(np.ascontiguousarray(value, np.float32).tobytes())

    def frame(self) -> np.ndarray:
        """Clear, draw, (resolve,) read back; the (H, W, 4) buffer, rows bottom-up."""
        self.draw_fbo.use()
        self.ctx.enable(self.ctx.DEPTH_TEST | self.ctx.CULL_FACE)
        self.ctx.front_face, self.ctx.cull_face = "ccw", "back"   # glshade's own state differs
        self.draw_fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        self.vao.render()
        if self.draw_fbo is not self.fbo:
            self.ctx.copy_framebuffer(self.fbo, self.draw_fbo)
        self.fbo.read_into(self.out, components=4, dtype=self.dtype)
        return self.out

    def release(self) -> None:
        for obj in (self.vao, self.ibo, *self.vbo, self.fbo, self.color, self.depth, self.prog,
                    *self.extra):
            obj.release()
