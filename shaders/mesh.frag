#version 330 core
// Phong shading lights each fragment with the renormalised interpolated normal; Gouraud and
// flat write the colour the vertex stage computed. Alpha 1 marks coverage.
#include "lighting.glsl"

#if SHADING_PHONG
in vec3 v_position;
in vec3 v_normal;
#if BRDF_ANISO
in vec3 v_tangent;
#else
const vec3 v_tangent = vec3(0.0);
#endif
#if VERTEX_COLORS
in vec3 v_color;
#else
const vec3 v_color = vec3(1.0);   // not interpolated: exactly 1, as the reference has it
#endif
#elif SHADING_GOURAUD
in vec3 v_front;
in vec3 v_back;
#else
flat in vec3 v_front;
flat in vec3 v_back;
#endif

layout(location = 0) out vec4 f_color;
#if TILED
uniform ivec2 u_tile_grid;   // (tile size in pixels, tile columns)
#endif

void main() {
#if SHADING_PHONG
    vec3 N = safe_normalize(v_normal);
#if TWO_SIDED
    if (!gl_FrontFacing) N = -N;
#endif
    vec3 V = safe_normalize(-v_position);
#if TILED
    // gl_FragCoord is in the flipped framebuffer: its y counts image rows from the top
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    select_tile((pixel.y / u_tile_grid.x) * u_tile_grid.y + pixel.x / u_tile_grid.x);
#endif
    f_color = vec4(shade(Surface(v_position, N, V, v_color, v_tangent)), 1.0);
#else
    f_color = vec4(gl_FrontFacing ? v_front : v_back, 1.0);
#endif
}
