// The Phong illumination model in GLSL: the twin of glshade/lighting.py.
// Same function names, argument order and meaning; the variant prelude
// (glshade/plan/variant.py, VariantKey.prelude) defines NUM_*_LIGHTS, ATTENUATED, RANGED, USE_SPECULAR, USE_EMISSIVE, SPECULAR_BLINN,
// SPECULAR_COOK_TORRANCE, FRESNEL_SCHLICK, SHININESS_ZERO; texture maps add DIFFUSE_MAP,
// SPECULAR_MAP, EMISSIVE_MAP, NORMAL_MAP, TEXTURED and SPLIT_LIGHTING (flat / Gouraud with a
// colour map: shade_parts per vertex, textured_color per fragment).
// Directions point away from the surface (L toward the light, V toward the eye); positions
// are eye-relative world coordinates, so the eye is at the origin.
//
//     I = ke + ka*c*Ia + sum_l att_l * spot_l * Il * (kd*c*max(N.L, 0) + ks*S_l)
//
// llvmpipe returns NaN for normalize(vec3(0)) and pow(x < 0, y): every pow base is clamped and
// every normalisation goes through safe_normalize.

const float SAFE_NORMALIZE_EPS = 1e-20;
const float ATTENUATION_EPS = 1e-20;
// Cook-Torrance clamps (identical in NumPy): N.V clamped, not zeroed; positive denominators.
const float CT_NV_MIN = 1e-4;
const float CT_VH_MIN = 1e-6;
const float CT_NH2_MIN = 1e-10;
const float PI = 3.14159265358979;

uniform vec3 u_ke;      // emissive
uniform vec3 u_ka;      // ambient reflectance
uniform vec3 u_kd;      // diffuse reflectance
uniform vec3 u_ks;      // specular reflectance
uniform float u_ns;     // shininess (phong, blinn)
uniform float u_roughness;  // Beckmann rms slope m (cook-torrance)
uniform float u_ior;    // index of refraction > 1 (cook-torrance Fresnel)
uniform vec3 u_Ia;      // scene ambient intensity

// Lights live in one std140 uniform block (glshade/plan/lightset.py light_block packs it); every
// entry is a vec4 whose xyz (or x, y) is used. Light counts are compile-time loop bounds.
#define NUM_LIGHTS (NUM_DIRECTIONAL_LIGHTS + NUM_POINT_LIGHTS + NUM_SPOT_LIGHTS)
#if NUM_LIGHTS > 0
layout(std140) uniform Lights {
#if NUM_DIRECTIONAL_LIGHTS > 0
    vec4 u_dir_L[NUM_DIRECTIONAL_LIGHTS];       // unit, toward the light
    vec4 u_dir_I[NUM_DIRECTIONAL_LIGHTS];
#endif
#if NUM_POINT_LIGHTS > 0
    vec4 u_point_pos[NUM_POINT_LIGHTS];         // eye-relative
    vec4 u_point_I[NUM_POINT_LIGHTS];
    vec4 u_point_att[NUM_POINT_LIGHTS];         // (a, b, c, range; inf: none)
#endif
#if NUM_SPOT_LIGHTS > 0
    vec4 u_spot_pos[NUM_SPOT_LIGHTS];
    vec4 u_spot_dir[NUM_SPOT_LIGHTS];           // unit cone axis
    vec4 u_spot_I[NUM_SPOT_LIGHTS];
    vec4 u_spot_att[NUM_SPOT_LIGHTS];           // (a, b, c, range; inf: none)
    vec4 u_spot_cone[NUM_SPOT_LIGHTS];          // (cos(cutoff), exponent)
#endif
};
#endif

#if TILED
// Tiled light lists (glshade/plan/tiles.py): one draw's RGBA32I texels from u_tile_base on, in
// rows of 1024; texel t = tile t's header (point_start, n_point, spot_start, n_spot), the
// point indices four to a texel from point_start, the spot indices from spot_start (texel
// offsets relative to u_tile_base).
uniform isampler2D u_light_lists;
uniform int u_tile_base;
ivec4 tile_header = ivec4(0);   // the list shade() sums: set by select_tile

ivec4 light_list_texel(int k) {
    k += u_tile_base;
    return texelFetch(u_light_lists, ivec2(k & 1023, k >> 10), 0);
}

// Make shade() sum tile t's point and spot lights only.
void select_tile(int t) {
    tile_header = light_list_texel(t);
}
#endif

// v / |v|, or 0 where max|v_i| < 1e-20 (scaled first, so 1e30 does not overflow).
vec3 safe_normalize(vec3 v) {
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if (!(m >= SAFE_NORMALIZE_EPS)) return vec3(0.0);
    vec3 u = v * (1.0 / m);
    return u * inversesqrt(dot(u, u));
}

// 1 / (a + b*d + c*d^2); coeffs = (a, b, c), d = distance in world units.
float attenuation(vec3 coeffs, float d) {
    return 1.0 / max(coeffs.x + coeffs.y * d + coeffs.z * d * d, ATTENUATION_EPS);
}

// Range window max(1 - (d/r)^4, 0)^2 at distance d of a light of range r > 0: exactly 0 for
// d >= r; r = inf (no range) gives exactly 1.
float range_window(float d, float r) {
    if (!(d < r)) return 0.0;
    float x = d / r;
    float x2 = x * x;
    float w = max(1.0 - x2 * x2, 0.0);
    return w * w;
}

// Distance falloff of a point or spot light at offset Lv from P: attenuation (ATTENUATED)
// times range_window (RANGED), else 1; coeffs = (a, b, c), r = range (inf: none).
float falloff(vec3 coeffs, float r, vec3 Lv) {
#if ATTENUATED || RANGED
    float d = length(Lv);
#endif
#if ATTENUATED
    float att = attenuation(coeffs, d);
#else
    float att = 1.0;
#endif
#if RANGED
    att *= range_window(d, r);
#endif
    return att;
}

// max(-L.D, 0)^exponent inside the cone -L.D >= cos_cutoff, else 0 (exponent 0 gives 1).
float spot_factor(vec3 L, vec3 D, float cos_cutoff, float exponent) {
    float c = -dot(L, D);
    if (!(c >= cos_cutoff)) return 0.0;
    return exponent == 0.0 ? 1.0 : pow(max(c, 0.0), exponent);
}

// Lambert term max(N.L, 0).
float diffuse(vec3 N, vec3 L) {
    return max(dot(N, L), 0.0);
}

// Fresnel reflectance at cos_d = V.H of a dielectric of index ior > 1: exact unpolarised
// (FRESNEL_SCHLICK 0; g - c written as (ior^2 - 1)/(g + c)) or Schlick with
// F0 = ((ior - 1)/(ior + 1))^2.
float fresnel_reflectance(float cos_d, float ior) {
    float c = clamp(cos_d, 0.0, 1.0);
#if FRESNEL_SCHLICK
    float f0 = (ior - 1.0) / (ior + 1.0);
    f0 *= f0;
    float x = 1.0 - c;
    float x2 = x * x;
    return f0 + (1.0 - f0) * (x2 * x2 * x);
#else
    float k = (ior - 1.0) * (ior + 1.0);   // ior^2 - 1 without cancellation near 1
    float gc = sqrt(k + c * c) + c;
    float a = k / (gc * gc);
    float b = (c * gc - 1.0) / (c * k / gc + 1.0);
    return 0.5 * a * a * (1.0 + b * b);
#endif
}

// Smith masking G1 = 1 / (1 + Lambda) of the Beckmann surface for a direction at cos_theta:
// Lambda = (exp(-a^2)/(a sqrt(pi)) - erfc(a)) / 2, a = cos / (m sin), erfc by Abramowitz &
// Stegun 7.1.26 (the NumPy twin's constants); 0 for cos <= 0, 1 at cos = 1.
float smith_g1(float cos_theta, float roughness) {
    float c = clamp(cos_theta, 0.0, 1.0);
    float s = sqrt(max(1.0 - c * c, 0.0));
    if (!(c > 0.0)) return 0.0;
    if (!(s > 0.0)) return 1.0;
    float a = c / (roughness * s);
    float t = 1.0 / (1.0 + 0.3275911 * a);
    float poly = 0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027
                 + t * 1.061405429)));
    float lam = 0.5 * exp(-a * a) * (1.0 / (a * 1.7724538509055159) - t * poly);
    return 1.0 / (1.0 + max(lam, 0.0));
}

// Cook-Torrance S = F(V.H) * D * G / (4 N.V), glshade's units (no pi): D = exp(-tan^2/m^2) /
// (m^2 cos^4) at the N-H angle, tan^2 = |N x H|^2 / (N.H)^2 (cross product: accurate near the
// peak); G = min(1, 2 N.H min(N.V, N.L) / V.H), or smith_g1(N.L) smith_g1(N.V) with
// MASKING_SMITH; N.V >= 1e-4 clamped, 0 where N.L <= 0.
float cook_torrance(vec3 N, vec3 L, vec3 V, float roughness, float ior) {
    vec3 H = safe_normalize(L + V);
    float nl = max(dot(N, L), 0.0);
    float nv = max(dot(N, V), CT_NV_MIN);
    float nh = max(dot(N, H), 0.0);
    float vh = max(dot(V, H), CT_VH_MIN);
    vec3 t = cross(N, H);
    float s2 = dot(t, t);
    float nh2 = max(nh * nh, CT_NH2_MIN);
    float m2 = roughness * roughness;
    float d = exp(-s2 / (nh2 * m2)) / (m2 * nh2 * nh2);
#if MASKING_SMITH
    float g = smith_g1(nl, roughness) * smith_g1(nv, roughness);
#else
    float g = min(1.0, 2.0 * nh * min(nv, nl) / vh);
#endif
    return fresnel_reflectance(vh, ior) * d * g / (4.0 * nv);
}

// S: max(R.V, 0)^ns, R = 2(N.L)N - L (phong), max(N.H, 0)^ns, H = norm(L + V) (SPECULAR_BLINN),
// or cook_torrance(roughness, ior) (SPECULAR_COOK_TORRANCE; ns unused); 0 wherever N.L <= 0;
// SHININESS_ZERO (phong / blinn only) gives 1 wherever N.L > 0 (no pow).
float specular(vec3 N, vec3 L, vec3 V, float ns, float roughness, float ior) {
    float nl = dot(N, L);
    if (!(nl > 0.0)) return 0.0;
#if SPECULAR_COOK_TORRANCE
    return cook_torrance(N, L, V, roughness, ior);
#else
#if SPECULAR_BLINN
    float x = dot(N, safe_normalize(L + V));
#else
    float x = dot(2.0 * nl * N - L, V);
#endif
#if SHININESS_ZERO
    return 1.0;
#else
    return pow(max(x, 0.0), ns);
#endif
#endif
}

// The surface point being lit (the NumPy twin: glshade.lighting.Surface, the same fields).
struct Surface {
    vec3 position;   // P: eye-relative world position
    vec3 normal;     // N: unit normal (facing the eye for a back face of a two-sided draw)
    vec3 view;       // V: unit direction toward the eye
    vec3 color;      // c: per-point colour multiplying ka and kd
    vec3 tangent;    // T: tangent (any length), read only by an anisotropic table
};

#if BRDF_ANISO
vec3 tabulated_brdf_aniso(vec3 N, vec3 T, vec3 L, vec3 V);   // defined at the end of this file
#elif BRDF_TABLE
vec3 tabulated_brdf(vec3 N, vec3 L, vec3 V);   // defined at the end of this file
#endif

// att * Il * (kd*c*diffuse + ks*specular) for one light at surface s, or att * Il * c *
// tabulated_brdf for a tabulated material (BRDF_TABLE), tabulated_brdf_aniso with the tangent
// for an anisotropic one (BRDF_ANISO; the tangent is unused otherwise).
vec3 light_term(Surface s, vec3 L, float att, vec3 intensity) {
#if BRDF_ANISO
    return att * intensity * s.color * tabulated_brdf_aniso(s.normal, s.tangent, L, s.view);
#elif BRDF_TABLE
    return att * intensity * s.color * tabulated_brdf(s.normal, L, s.view);
#endif
    vec3 term = u_kd * s.color * diffuse(s.normal, L);
#if USE_SPECULAR
    term += u_ks * specular(s.normal, L, s.view, u_ns, u_roughness, u_ior);
#endif
    return att * intensity * term;
}

// Skip the rest of a light's term where it is provably beyond its range r (d^2 > r^2 with a
// margin over float32 rounding, so d > r and the range window would give exactly 0): the
// same value, and in a tile's list most pixels are beyond most lights.
#if TILED && RANGED
#define BEYOND_RANGE(Lv, r) (dot(Lv, Lv) > (r) * (r) * 1.0001)
#else
#define BEYOND_RANGE(Lv, r) false
#endif

#if NUM_POINT_LIGHTS > 0
// The term of point light i of the block at surface s.
vec3 point_light(int i, Surface s) {
    vec3 Lv = u_point_pos[i].xyz - s.position;
    if (BEYOND_RANGE(Lv, u_point_att[i].w)) return vec3(0.0);
    vec3 L = safe_normalize(Lv);
    float att = falloff(u_point_att[i].xyz, u_point_att[i].w, Lv);
    return light_term(s, L, att, u_point_I[i].xyz);
}
#endif

#if NUM_SPOT_LIGHTS > 0
// The term of spot light i of the block at surface s.
vec3 spot_light(int i, Surface s) {
    vec3 Lv = u_spot_pos[i].xyz - s.position;
    if (BEYOND_RANGE(Lv, u_spot_att[i].w)) return vec3(0.0);
    vec3 L = safe_normalize(Lv);
    float att = falloff(u_spot_att[i].xyz, u_spot_att[i].w, Lv);
    att *= spot_factor(L, u_spot_dir[i].xyz, u_spot_cone[i].x, u_spot_cone[i].y);
    return light_term(s, L, att, u_spot_I[i].xyz);
}
#endif

// Outgoing intensity at surface s.  TILED: summing the point and spot lights of the tile
// select_tile chose.
vec3 shade(Surface s) {
    vec3 I = u_ka * s.color * u_Ia;
#if USE_EMISSIVE
    I += u_ke;
#endif
#if NUM_DIRECTIONAL_LIGHTS > 0
    for (int i = 0; i < NUM_DIRECTIONAL_LIGHTS; ++i)
        I += light_term(s, u_dir_L[i].xyz, 1.0, u_dir_I[i].xyz);
#endif
#if NUM_POINT_LIGHTS > 0
#if TILED   // the tile's list: a run-time bound, index k in texel k / 4, component k % 4
    for (int k = 0; k < tile_header.y; ++k)
        I += point_light(light_list_texel(tile_header.x + (k >> 2))[k & 3], s);
#else
    for (int i = 0; i < NUM_POINT_LIGHTS; ++i)
        I += point_light(i, s);
#endif
#endif
#if NUM_SPOT_LIGHTS > 0
#if TILED
    for (int k = 0; k < tile_header.w; ++k)
        I += spot_light(light_list_texel(tile_header.z + (k >> 2))[k & 3], s);
#else
    for (int i = 0; i < NUM_SPOT_LIGHTS; ++i)
        I += spot_light(i, s);
#endif
#endif
    return I;
}

#if SPLIT_LIGHTING || SPECULAR_MAP || EMISSIVE_MAP
// The two parts of shade(s) that texture maps scale differently: added = the specular terms
// plus ke (shade with c = 0, so ka*c*Ia and kd*c*... vanish exactly), base = the rest (ambient
// and diffuse, which a diffuse texel modulates; everything of a tabulated BRDF).  Without
// specular and emissive terms added is exactly 0 and is not computed.
void shade_parts(Surface s, out vec3 base, out vec3 added) {
#if USE_SPECULAR || USE_EMISSIVE
    added = shade(Surface(s.position, s.normal, s.view, vec3(0.0), s.tangent));
    base = shade(s) - added;
#else
    added = vec3(0.0);
    base = shade(s);
#endif
}

// The textured colour t_d * base + t_s * (added - ke) + t_e * ke of shade_parts' two parts:
// the diffuse texel t_d modulates ambient + diffuse, the specular texel t_s the specular
// terms, the emissive texel t_e the emission ke.
vec3 textured_color(vec3 base, vec3 added, vec3 ke, vec3 t_d, vec3 t_s, vec3 t_e) {
    return t_d * base + t_s * (added - ke) + t_e * ke;
}
#endif

#if NORMAL_MAP
// The normal of a tangent-space normal map's texel (RGB in [0, 1]: n = 2 texel - 1) in the
// MikkTSpace frame of the fragment: T = the interpolated UV tangent (xyz) with bitangent sign
// w, B = w * (N x T), result safe_normalize(n.x T + n.y B + n.z N).
vec3 perturbed_normal(vec3 N, vec4 T, vec3 texel) {
    vec3 n = 2.0 * texel - 1.0;
    vec3 B = T.w * cross(N, T.xyz);
    return safe_normalize(n.x * T.xyz + n.y * B + n.z * N);
}
#endif

// --- tabulated BRDFs (glshade/model/brdf_table.py: MERL's half/difference layout) ----------

// atan(y, x) in (-pi, pi], and 0 at y = x = 0 (GLSL leaves atan(0, 0) undefined).
float safe_atan2(float y, float x) {
    return (y == 0.0 && x == 0.0) ? 0.0 : atan(y, x);
}

// (theta_h, theta_d, phi_d), radians, of the pair (L, V) about N: angles as atan2 of |cross|
// and dot; phi_d = azimuth of L about H from X = safe_normalize((N.H) H - N) toward H x X,
// folded into [0, pi] by + pi (reciprocity).
vec3 rusinkiewicz(vec3 N, vec3 L, vec3 V) {
    vec3 H = safe_normalize(L + V);
    float nh = dot(N, H);
    float theta_h = safe_atan2(length(cross(N, H)), nh);
    float theta_d = safe_atan2(length(cross(L, H)), dot(L, H));
    vec3 X = safe_normalize(nh * H - N);
    float phi = safe_atan2(dot(L, cross(H, X)), dot(L, X));
    return vec3(theta_h, theta_d, phi < 0.0 ? phi + PI : phi);
}

#if BRDF_TABLE
uniform sampler3D u_brdf_table;   // RGB32F, size (n_p, n_d, n_h) (anisotropic: (n, n, n * n)),
                                  // read with texelFetch only
#endif

#if BRDF_TABLE && !BRDF_ANISO

// f (1/sr): the table trilinearly interpolated at angles = (theta_h, theta_d, phi_d); texel
// coordinates u_h = n_h sqrt(theta_h / (pi/2)) - 1/2, u_d = n_d theta_d / (pi/2) - 1/2
// (clamped to [0, n-1]), u_p = n_p phi_d / pi - 1/2 (wrapped modulo n_p).
vec3 brdf_lookup(vec3 angles) {
    ivec3 n = textureSize(u_brdf_table, 0);      // (n_p, n_d, n_h)
    float u_h = float(n.z) * sqrt(clamp(angles.x / (0.5 * PI), 0.0, 1.0)) - 0.5;
    float u_d = float(n.y) * clamp(angles.y / (0.5 * PI), 0.0, 1.0) - 0.5;
    float u_p = float(n.x) * (angles.z / PI) - 0.5;
    float x_h = clamp(u_h, 0.0, float(n.z - 1)), x_d = clamp(u_d, 0.0, float(n.y - 1));
    float f_h = min(floor(x_h), float(n.z - 2)), f_d = min(floor(x_d), float(n.y - 2));
    float f_p = floor(u_p);
    float t_h = x_h - f_h, t_d = x_d - f_d, t_p = u_p - f_p;
    int h0 = int(f_h), d0 = int(f_d);
    int p0 = int(f_p) - n.x * int(floor(f_p / float(n.x)));   // f_p mod n_p, in [0, n_p)
    p0 = clamp(p0, 0, n.x - 1);
    int p1 = p0 + 1 == n.x ? 0 : p0 + 1;
    vec3 out_f = vec3(0.0);
    for (int a = 0; a < 2; ++a) {
        float wh = a == 0 ? 1.0 - t_h : t_h;
        for (int b = 0; b < 2; ++b) {
            float wd = b == 0 ? 1.0 - t_d : t_d;
            for (int k = 0; k < 2; ++k) {
                float wp = k == 0 ? 1.0 - t_p : t_p;
                ivec3 texel = ivec3(k == 0 ? p0 : p1, d0 + b, h0 + a);
                out_f += (wh * wd * wp) * texelFetch(u_brdf_table, texel, 0).rgb;
            }
        }
    }
    return out_f;
}

// pi * f(L, V) * max(N.L, 0) of a tabulated BRDF (glshade's units: ks*S of the analytic
// models); f = brdf_lookup at rusinkiewicz(N, L, V).
vec3 tabulated_brdf(vec3 N, vec3 L, vec3 V) {
    return PI * brdf_lookup(rusinkiewicz(N, L, V)) * diffuse(N, L);
}
#endif

// --- anisotropic tables (glshade/model/brdf_aniso.py: equal-area disk about N) ----------

#if BRDF_ANISO
// (a, b) of the unit direction W: (W.Tp, W.B) / sqrt(1 + max(N.W, 0)), the Lambert
// equal-area projection about N in the frame (Tp, B, N).
vec2 disk_coordinates(vec3 N, vec3 Tp, vec3 B, vec3 W) {
    float s = 1.0 / sqrt(1.0 + max(dot(N, W), 0.0));
    return vec2(dot(W, Tp) * s, dot(W, B) * s);
}

// (a_i, b_i, a_o, b_o) of the pair (L, V); Tp = safe_normalize(T - (N.T) N), B = N x Tp.
vec4 aniso_coordinates(vec3 N, vec3 T, vec3 L, vec3 V) {
    vec3 Tp = safe_normalize(T - dot(N, T) * N);
    vec3 B = cross(N, Tp);
    return vec4(disk_coordinates(N, Tp, B, L), disk_coordinates(N, Tp, B, V));
}

// Lower and upper index of the interpolation cell at texel coordinate u (nodes at integers),
// clamped to [0, n-1], and the upper weight t (glshade.lighting.table_axis, not periodic).
ivec2 table_axis(float u, int n, out float t) {
    float x = clamp(u, 0.0, float(n - 1));
    float f = min(floor(x), float(n - 2));
    t = x - f;
    return ivec2(int(f), int(f) + 1);
}

// f (1/sr): the (n, n, n, n) table 4-linearly interpolated at c = (a_i, b_i, a_o, b_o);
// u = (n - 1) (c + 1) / 2 per axis (clamped).  Texel (b_o, a_o, a_i * n + b_i).
vec3 aniso_lookup(vec4 c) {
    int n = textureSize(u_brdf_table, 0).x;
    float h = 0.5 * float(n - 1);
    float t[4];
    ivec2 ia = table_axis(h * (c.x + 1.0), n, t[0]);
    ivec2 ib = table_axis(h * (c.y + 1.0), n, t[1]);
    ivec2 ic = table_axis(h * (c.z + 1.0), n, t[2]);
    ivec2 id = table_axis(h * (c.w + 1.0), n, t[3]);
    vec3 out_f = vec3(0.0);
    for (int a = 0; a < 2; ++a) {
        float wa = a == 0 ? 1.0 - t[0] : t[0];
        for (int b = 0; b < 2; ++b) {
            float wb = wa * (b == 0 ? 1.0 - t[1] : t[1]);
            for (int k = 0; k < 2; ++k) {
                float wc = wb * (k == 0 ? 1.0 - t[2] : t[2]);
                for (int d = 0; d < 2; ++d) {
                    float w = wc * (d == 0 ? 1.0 - t[3] : t[3]);
                    ivec3 texel = ivec3(id[d], ic[k], ia[a] * n + ib[b]);
                    out_f += w * texelFetch(u_brdf_table, texel, 0).rgb;
                }
            }
        }
    }
    return out_f;
}

// pi * f(L, V) * max(N.L, 0) of an anisotropic table (glshade's units); f = aniso_lookup at
// aniso_coordinates(N, T, L, V).
vec3 tabulated_brdf_aniso(vec3 N, vec3 T, vec3 L, vec3 V) {
    return PI * aniso_lookup(aniso_coordinates(N, T, L, V)) * diffuse(N, L);
}
#endif
