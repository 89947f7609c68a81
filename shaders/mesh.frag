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
#if SPLIT_LIGHTING
in vec3 v_front_added;
in vec3 v_back_added;
#endif
#else
flat in vec3 v_front;
flat in vec3 v_back;
#if SPLIT_LIGHTING
flat in vec3 v_front_added;
flat in vec3 v_back_added;
#endif
#endif
#if TEXTURED
in vec2 v_uv;
#endif
#if NORMAL_MAP
in vec4 v_uv_tangent;
uniform sampler2D u_normal_map;
#endif
// Colour maps: SRGB8_ALPHA8 textures (GL decodes each texel before filtering) or RGBA32F.
#if DIFFUSE_MAP
uniform sampler2D u_diffuse_map;
#define T_DIFFUSE texture(u_diffuse_map, v_uv).rgb
#else
#define T_DIFFUSE vec3(1.0)
#endif
#if SPECULAR_MAP
uniform sampler2D u_specular_map;
#define T_SPECULAR texture(u_specular_map, v_uv).rgb
#else
#define T_SPECULAR vec3(1.0)
#endif
#if EMISSIVE_MAP
uniform sampler2D u_emissive_map;
#define T_EMISSIVE texture(u_emissive_map, v_uv).rgb
#else
#define T_EMISSIVE vec3(1.0)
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
#if NORMAL_MAP
    N = perturbed_normal(N, v_uv_tangent, texture(u_normal_map, v_uv).rgb);
#endif
    vec3 V = safe_normalize(-v_position);
#if TILED
    // gl_FragCoord is in the flipped framebuffer: its y counts image rows from the top
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    select_tile((pixel.y / u_tile_grid.x) * u_tile_grid.y + pixel.x / u_tile_grid.x);
#endif
#if SPECULAR_MAP || EMISSIVE_MAP
    vec3 base, added;
    shade_parts(Surface(v_position, N, V, v_color, v_tangent), base, added);
    f_color = vec4(textured_color(base, added, u_ke, T_DIFFUSE, T_SPECULAR, T_EMISSIVE), 1.0);
#elif DIFFUSE_MAP   // a diffuse map alone multiplies c, as a vertex colour does: one shade()
    f_color = vec4(shade(Surface(v_position, N, V, v_color * T_DIFFUSE, v_tangent)), 1.0);
#else
    f_color = vec4(shade(Surface(v_position, N, V, v_color, v_tangent)), 1.0);
#endif
#elif SPLIT_LIGHTING
    f_color = vec4(textured_color(gl_FrontFacing ? v_front : v_back,
                                  gl_FrontFacing ? v_front_added : v_back_added, u_ke,
                                  T_DIFFUSE, T_SPECULAR, T_EMISSIVE), 1.0);
#else
    f_color = vec4(gl_FrontFacing ? v_front : v_back, 1.0);
#endif
}
