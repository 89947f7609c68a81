#version 330 core
// One vertex stage for all shadings; the prelude picks SHADING_FLAT / _GOURAUD / _PHONG.
// Positions arrive relative to the mesh origin; u_model_rel maps them to eye-relative world
// space (composed in float64 on the CPU), so no large coordinate ever reaches float32.
#include "lighting.glsl"

uniform mat4 u_mvp;             // mesh-local -> clip
uniform mat4 u_model_rel;       // mesh-local -> eye-relative world
uniform mat3 u_normal_matrix;   // inverse transpose of the model matrix's 3x3 part

in vec3 in_position;
in vec3 in_normal;              // vertex normal; face normal for flat shading
#if SHADING_FLAT
in vec3 in_centroid;            // face centroid, mesh-local
#endif
#if VERTEX_COLORS
in vec3 in_color;
#endif
#if BRDF_ANISO
in vec3 in_tangent;             // mesh-local tangent (face mean for flat shading)
#endif
#if TEXTURED
in vec2 in_uv;                  // texture coordinates (per corner for flat shading)
out vec2 v_uv;
#endif
#if NORMAL_MAP
in vec4 in_uv_tangent;          // UV tangent (xyz, mesh-local) and bitangent sign (w)
out vec4 v_uv_tangent;
#endif

#if SHADING_PHONG
out vec3 v_position;
out vec3 v_normal;
#if BRDF_ANISO
out vec3 v_tangent;
#endif
#if VERTEX_COLORS
out vec3 v_color;
#endif
#elif SHADING_GOURAUD
out vec3 v_front;
out vec3 v_back;
#if SPLIT_LIGHTING
out vec3 v_front_added;         // shade_parts: the specular + emissive part
out vec3 v_back_added;
#endif
#else
flat out vec3 v_front;
flat out vec3 v_back;
#if SPLIT_LIGHTING
flat out vec3 v_front_added;
flat out vec3 v_back_added;
#endif
#endif

void main() {
#if VERTEX_COLORS
    vec3 c = in_color;
#else
    vec3 c = vec3(1.0);
#endif
    gl_Position = u_mvp * vec4(in_position, 1.0);
    vec3 N = safe_normalize(u_normal_matrix * in_normal);
#if BRDF_ANISO
    vec3 T = mat3(u_model_rel) * in_tangent;   // tangents move with the surface
#else
    vec3 T = vec3(0.0);
#endif
#if TEXTURED
    v_uv = in_uv;
#endif
#if NORMAL_MAP
    v_uv_tangent = vec4(mat3(u_model_rel) * in_uv_tangent.xyz, in_uv_tangent.w);
#endif
#if SHADING_PHONG
    v_position = (u_model_rel * vec4(in_position, 1.0)).xyz;
    v_normal = N;
#if BRDF_ANISO
    v_tangent = T;
#endif
#if VERTEX_COLORS
    v_color = c;
#endif
#else
#if SHADING_FLAT
    vec3 P = (u_model_rel * vec4(in_centroid, 1.0)).xyz;
#else
    vec3 P = (u_model_rel * vec4(in_position, 1.0)).xyz;
#endif
    vec3 V = safe_normalize(-P);
#if SPLIT_LIGHTING
    shade_parts(Surface(P, N, V, c, T), v_front, v_front_added);
#if TWO_SIDED
    shade_parts(Surface(P, -N, V, c, T), v_back, v_back_added);
#else
    v_back = v_front;
    v_back_added = v_front_added;
#endif
#else
    v_front = shade(Surface(P, N, V, c, T));
#if TWO_SIDED
    v_back = shade(Surface(P, -N, V, c, T));
#else
    v_back = v_front;
#endif
#endif
#endif
}
