// glshade view: Gouraud | Phong | |G - P| in WebGL2 with glshade's own GLSL (converted to
// GLSL ES 3.00 by glshade/view/shaders.py; no shader text lives in this file except the
// wireframe overlay).  Everything follows what glshade's GL backend uploads
// (glshade/gl/programs.py uniform_values, glshade/plan/lightset.py light_block,
// glshade/plan/transforms.py mesh_transform, glshade/gl/upload.py):
// mesh-local float32 positions (float64 minus origin), float64-composed matrices rounded once to
// float32, eye-relative light positions, the flipped framebuffer (row 0 = top, front faces
// clockwise), an RGBA32F target cleared to (background, 0), 8-bit quantisation rint(c * 255)
// in float32 with round-half-even.  Plain JavaScript, no build step, no network access.
(function () {
"use strict";

const DATA = JSON.parse(document.getElementById("glshade-data").textContent);
const W = DATA.size[0], H = DATA.size[1];
const $ = (id) => document.getElementById(id);
const errors = [];
function fail(msg) { errors.push(msg); $("error").textContent = errors.join("\n"); throw new Error(msg); }

// ---------------------------------------------------------------- data decoding
function bytes(b64) {
  const s = atob(b64), u = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) u[i] = s.charCodeAt(i);
  return u;
}
const f64 = (b) => new Float64Array(bytes(b).buffer);
const f32 = (b) => new Float32Array(bytes(b).buffer);
const u32 = (b) => new Uint32Array(bytes(b).buffer);

// ---------------------------------------------------------------- float64 math (row-major 4x4)
function mul(a, b) {
  const o = new Array(16);
  for (let r = 0; r < 4; r++) for (let c = 0; c < 4; c++) {
    let s = a[r * 4] * b[c];
    for (let k = 1; k < 4; k++) s += a[r * 4 + k] * b[k * 4 + c];
    o[r * 4 + c] = s;
  }
  return o;
}
const translation = (v) => [1, 0, 0, v[0], 0, 1, 0, v[1], 0, 0, 1, v[2], 0, 0, 0, 1];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const scale3 = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
function normalize(v) { const n = Math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); return [v[0] / n, v[1] / n, v[2] / n]; }
function unit(v) {  // glshade/model/lights.py _unit_direction: scale by the largest |component| first
  const m = Math.max(Math.abs(v[0]), Math.abs(v[1]), Math.abs(v[2]));
  const d = [v[0] / m, v[1] / m, v[2] / m];
  const n = Math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  return [d[0] / n, d[1] / n, d[2] / n];
}
function rotate(v, axis, angle) {  // Rodrigues, axis unit
  const c = Math.cos(angle), s = Math.sin(angle), k = axis, kv = cross(k, v), kd = dot(k, v);
  return [0, 1, 2].map((i) => v[i] * c + kv[i] * s + k[i] * kd * (1 - c));
}
// plan.transforms.view_rotation: pyrr look-at with the eye at the origin, transposed
function viewRotation(eye, target, up) {
  const fwd = normalize(sub(target, eye));
  const side = normalize(cross(fwd, up));
  const u = normalize(cross(side, fwd));
  return [side[0], side[1], side[2], -0, u[0], u[1], u[2], -0, -fwd[0], -fwd[1], -fwd[2], 0, 0, 0, 0, 1];
}
// plan.transforms.projection_matrix (pyrr formulas, same operation order)
function projection(cam, aspect) {
  if (cam.projection === "perspective") {
    const ymax = cam.near * Math.tan(cam.fov_y * Math.PI / 360.0), xmax = ymax * aspect;
    const l = -xmax, r = xmax, b = -ymax, t = ymax, n = cam.near, f = cam.far;
    const A = (r + l) / (r - l), B = (t + b) / (t - b), C = -(f + n) / (f - n);
    const D = -2.0 * f * n / (f - n), E = 2.0 * n / (r - l), F = 2.0 * n / (t - b);
    return [E, 0, A, 0, 0, F, B, 0, 0, 0, C, D, 0, 0, -1, 0];
  }
  const hh = cam.height / 2.0, hw = hh * aspect, n = cam.near, f = cam.far;
  const rml = 2 * hw, tmb = 2 * hh, fmn = f - n;
  return [2.0 / rml, 0, 0, -(hw + -hw) / rml, 0, 2.0 / tmb, 0, -(hh + -hh) / tmb,
          0, 0, -2.0 / fmn, -(f + n) / fmn, 0, 0, 0, 1];
}
const FLIP = [1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];   // plan.transforms.FRAMEBUFFER_FLIP
function inv3T(m) {  // inverse transpose of the 3x3 part of row-major 4x4 m, row-major 3x3
  const a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], i = m[10];
  const A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
  const det = a * A + b * B + c * C;
  const inv = [A, -(b * i - c * h), b * f - c * e, B, a * i - c * g, -(a * f - c * d),
               C, -(a * h - b * g), a * e - b * d].map((x) => x / det);
  return [inv[0], inv[3], inv[6], inv[1], inv[4], inv[7], inv[2], inv[5], inv[8]];
}
function colMajor(m, n) {  // row-major n x n -> Float32Array column-major (GL order)
  const o = new Float32Array(n * n);
  for (let r = 0; r < n; r++) for (let c = 0; c < n; c++) o[c * n + r] = m[r * n + c];
  return o;
}
// frame.quantize: rint(float32(clamp(c, 0, 1)) * 255f), round half to even
function q8(c) {
  if (!(c > 0)) return 0;               // NaN -> 0 as nan_to_num, negatives -> 0
  if (c > 1) c = 1;
  const x = Math.fround(Math.fround(c) * 255), fl = Math.floor(x), d = x - fl;
  return d > 0.5 ? fl + 1 : d < 0.5 ? fl : (fl % 2 === 0 ? fl : fl + 1);
}

// ---------------------------------------------------------------- WebGL2 setup
const glCanvas = document.createElement("canvas");
glCanvas.width = W; glCanvas.height = H;
const gl = glCanvas.getContext("webgl2", { antialias: false, depth: true, preserveDrawingBuffer: false });
if (!gl) fail("WebGL2 is not available in this browser");
const floatTargets = !!gl.getExtension("EXT_color_buffer_float");
const dbg = gl.getExtension("WEBGL_debug_renderer_info");
const rendererName = dbg ? gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);

function compile(type, src, what) {
  const s = gl.createShader(type);
  gl.shaderSource(s, src); gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) fail(`compiling ${what} failed:\n${gl.getShaderInfoLog(s)}`);
  return s;
}
const ATTRIBS = ["in_position", "in_normal", "in_centroid", "in_color"];
function link(vs, fs, what) {
  const p = gl.createProgram();
  gl.attachShader(p, compile(gl.VERTEX_SHADER, vs, what + " (vertex)"));
  gl.attachShader(p, compile(gl.FRAGMENT_SHADER, fs, what + " (fragment)"));
  ATTRIBS.forEach((name, i) => gl.bindAttribLocation(p, i, name));
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) fail(`linking ${what} failed:\n${gl.getProgramInfoLog(p)}`);
  return p;
}
const LIGHTS_BINDING = 0;   // gl.programs.LIGHTS_BINDING
const UNIFORMS = ["u_mvp", "u_model_rel", "u_normal_matrix", "u_ke", "u_ka", "u_kd", "u_ks",
                  "u_ns", "u_Ia", "u_roughness", "u_ior"];
const programs = {};
function program(id) {      // compiled on first use, like gl.programs.ProgramCache
  if (!programs[id]) {
    const s = DATA.shaders[id];
    const p = link(s.vertex, s.fragment, `[${s.key}]`);
    const block = gl.getUniformBlockIndex(p, "Lights");
    if (block !== gl.INVALID_INDEX) gl.uniformBlockBinding(p, block, LIGHTS_BINDING);
    const loc = {};
    UNIFORMS.forEach((n) => { loc[n] = gl.getUniformLocation(p, n); });
    programs[id] = { p, loc, block };
  }
  return programs[id];
}

// geometry: GPU buffers like gl.upload.MeshBuffers (indexed for gouraud/phong, de-indexed for flat)
const geoCache = {};
function geometry(id) {
  if (geoCache[id]) return geoCache[id];
  const g = DATA.geometries[id], pos = f64(g.positions), o = g.origin, n = g.vertex_count;
  const local = new Float64Array(3 * n), local32 = new Float32Array(3 * n);
  for (let i = 0; i < n; i++) for (let k = 0; k < 3; k++) {
    local[3 * i + k] = pos[3 * i + k] - o[k]; local32[3 * i + k] = local[3 * i + k];
  }
  const idx = u32(g.indices), nrm = f32(g.normals), col = g.colors ? f64(g.colors) : null;
  const vao = gl.createVertexArray(); gl.bindVertexArray(vao);
  attrib(0, local32); attrib(1, nrm);
  if (col) attrib(3, new Float32Array(col));
  const ib = gl.createBuffer(); gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ib);
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, idx, gl.STATIC_DRAW);
  gl.bindVertexArray(null);
  geoCache[id] = { g, pos, local, idx, vao, col, count: idx.length, flatVao: null, wire: null };
  return geoCache[id];
}
function attrib(loc, data) {
  const b = gl.createBuffer(); gl.bindBuffer(gl.ARRAY_BUFFER, b);
  gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
  gl.enableVertexAttribArray(loc); gl.vertexAttribPointer(loc, 3, gl.FLOAT, false, 0, 0);
}
function flatVao(geo) {     // gl/upload.py flat buffers: corners, face normal, face centroid
  if (geo.flatVao) return geo.flatVao;
  const F = geo.idx.length / 3, P = new Float32Array(9 * F), N = new Float32Array(9 * F), C = new Float32Array(9 * F);
  const K = geo.col ? new Float32Array(9 * F) : null;
  for (let f = 0; f < F; f++) {
    const i0 = geo.idx[3 * f], i1 = geo.idx[3 * f + 1], i2 = geo.idx[3 * f + 2];
    const p = (i) => [geo.pos[3 * i], geo.pos[3 * i + 1], geo.pos[3 * i + 2]];
    const l = (i) => [geo.local[3 * i], geo.local[3 * i + 1], geo.local[3 * i + 2]];
    const a = p(i0), nrm = cross(sub(p(i1), a), sub(p(i2), a));
    const m = Math.max(Math.abs(nrm[0]), Math.abs(nrm[1]), Math.abs(nrm[2]));
    let fn = [0, 0, 0];
    if (m >= 1e-20) { const u = scale3(nrm, 1.0 / m); fn = scale3(u, 1 / Math.sqrt(Math.max(dot(u, u), 1.0))); }
    const la = l(i0), lb = l(i1), lc = l(i2);
    const ctr = [0, 1, 2].map((k) => (la[k] + lb[k] + lc[k]) / 3);
    [i0, i1, i2].forEach((vi, c) => {
      const j = 9 * f + 3 * c;
      for (let k = 0; k < 3; k++) { P[j + k] = geo.local[3 * vi + k]; N[j + k] = fn[k]; C[j + k] = ctr[k]; }
      if (K) for (let k = 0; k < 3; k++) K[j + k] = (geo.col[3 * i0 + k] + geo.col[3 * i1 + k] + geo.col[3 * i2 + k]) / 3;
    });
  }
  const vao = gl.createVertexArray(); gl.bindVertexArray(vao);
  attrib(0, P); attrib(1, N); attrib(2, C);
  if (K) attrib(3, K);
  gl.bindVertexArray(null);
  geo.flatVao = { vao, count: 3 * F };
  return geo.flatVao;
}
function wireVao(geo) {     // unique edges, for the overlay
  if (geo.wire) return geo.wire;
  const seen = new Set(), e = [];
  for (let f = 0; f < geo.idx.length; f += 3) for (let k = 0; k < 3; k++) {
    const a = geo.idx[f + k], b = geo.idx[f + (k + 1) % 3], key = a < b ? a * 4294967296 + b : b * 4294967296 + a;
    if (!seen.has(key)) { seen.add(key); e.push(a, b); }
  }
  const vao = gl.createVertexArray(); gl.bindVertexArray(vao);
  const pb = gl.createBuffer(); gl.bindBuffer(gl.ARRAY_BUFFER, pb);
  gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(geo.local), gl.STATIC_DRAW);
  gl.enableVertexAttribArray(0); gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
  const ib = gl.createBuffer(); gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ib);
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint32Array(e), gl.STATIC_DRAW);
  gl.bindVertexArray(null);
  geo.wire = { vao, count: e.length, tris: geo.vao, triCount: geo.count };
  return geo.wire;
}
// the one shader of this page's own: wireframe overlay lines (not part of the comparison)
const wireProg = link(
  "#version 300 es\nprecision highp float;\nuniform mat4 u_mvp;\nin vec3 in_position;\n" +
  "void main() { gl_Position = u_mvp * vec4(in_position, 1.0); }\n",
  "#version 300 es\nprecision highp float;\nuniform vec4 u_color;\nout vec4 f_color;\n" +
  "void main() { f_color = u_color; }\n", "wireframe overlay");

function target(internal, format, type) {   // colour texture + 24-bit depth, like gl.target.RenderTarget
  const tex = gl.createTexture(); gl.bindTexture(gl.TEXTURE_2D, tex);
  gl.texStorage2D(gl.TEXTURE_2D, 1, internal, W, H);
  const depth = gl.createRenderbuffer(); gl.bindRenderbuffer(gl.RENDERBUFFER, depth);
  gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT24, W, H);
  const fb = gl.createFramebuffer(); gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0);
  gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, depth);
  if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) fail("framebuffer incomplete");
  return { fb, format, type };
}
const colorTarget = floatTargets ? target(gl.RGBA32F, gl.RGBA, gl.FLOAT) : target(gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE);
const wireTarget = target(gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE);
const lightUbo = gl.createBuffer();

// ---------------------------------------------------------------- state
const init = DATA.meshes[0] ? DATA.meshes[0].material : { ns: 32, ka: [0.1, 0.1, 0.1], kd: [0.6, 0.6, 0.6], ks: [0.3, 0.3, 0.3], roughness: 0.3 };
function defaults() {
  return { tess: "scene", ns: null, ka: null, kd: null, ks: null, roughness: null,
           model: DATA.specular_model, yaw: 0, pitch: 0, zoom: 1, lyaw: 0, lpitch: 0,
           wire: false, flat: false, split: false, divider: 0.5, srgb: false };
}
let S = defaults();
function scaled(base, level) {   // keep the hue, set the largest component to level
  const m = Math.max(base[0], base[1], base[2]);
  if (m > 0) { const f = level / m; return base.map((x) => x * f); }
  return [level, level, level];
}
function camera() {
  const c = DATA.camera;
  if (S.yaw === 0 && S.pitch === 0 && S.zoom === 1) return c;
  const up = normalize(c.up);
  let d = sub(c.eye, c.target);
  d = rotate(d, up, S.yaw);
  const side = normalize(cross(up, d));
  const elev = Math.asin(Math.max(-1, Math.min(1, dot(normalize(d), up))));
  const lim = 1.45, pitch = Math.max(-lim - elev, Math.min(lim - elev, S.pitch));
  d = rotate(d, side, -pitch);
  return Object.assign({}, c, { eye: add(c.target, scale3(d, S.zoom)) });
}
function lights(cam) {
  return DATA.lights.map((L, i) => {
    if (i !== 0 || (S.lyaw === 0 && S.lpitch === 0)) return L;
    const up = normalize(cam.up), fwd = normalize(sub(cam.target, cam.eye)), side = normalize(cross(fwd, up));
    const rot = (v) => rotate(rotate(v, up, S.lyaw), side, S.lpitch);
    const out = Object.assign({}, L);
    if (L.kind === "directional") out.direction = unit(rot(L.direction));
    else out.position = add(cam.target, rot(sub(L.position, cam.target)));
    if (L.kind === "spot") out.direction = unit(rot(L.direction));
    return out;
  });
}
function material(m) {
  return { ke: m.ke, ka: S.ka === null ? m.ka : scaled(m.ka, S.ka), kd: S.kd === null ? m.kd : scaled(m.kd, S.kd),
           ks: S.ks === null ? m.ks : scaled(m.ks, S.ks), ns: S.ns === null ? m.ns : S.ns,
           roughness: S.roughness === null ? m.roughness : S.roughness, ior: m.ior, fresnel: m.fresnel };
}
function geometryId(mesh) {
  if (S.tess === "scene" || !mesh.icosphere) return mesh.geometry;
  return mesh.icosphere[DATA.ico_levels.indexOf(+S.tess)];
}

// plan.lightset.light_block: std140, every entry a vec4, groups in BLOCK_LAYOUT order
function lightBlock(ls, eye) {
  const by = { directional: [], point: [], spot: [] };
  ls.forEach((L) => by[L.kind].push(L));
  const arrays = {
    dir_L: by.directional.map((L) => L.direction.map((x) => -x)), dir_I: by.directional.map((L) => L.intensity),
    point_pos: by.point.map((L) => sub(L.position, eye)), point_I: by.point.map((L) => L.intensity),
    point_att: by.point.map((L) => L.attenuation),
    spot_pos: by.spot.map((L) => sub(L.position, eye)), spot_dir: by.spot.map((L) => L.direction),
    spot_I: by.spot.map((L) => L.intensity), spot_att: by.spot.map((L) => L.attenuation),
    spot_cone: by.spot.map((L) => [L.cos_cutoff, L.exponent]),
  };
  const rows = [];
  DATA.block_layout.forEach((group) => group.forEach((name) => arrays[name].forEach((v) => rows.push(v))));
  const out = new Float32Array(4 * rows.length);
  rows.forEach((v, r) => v.forEach((x, k) => { out[4 * r + k] = x; }));
  return out;
}
function cullMode(mesh, geo, cam) {   // plan.culling.face_culling("auto")
  if (!geo.g.closed || DATA.two_sided) return "none";
  geo.spheres = geo.spheres || new Map();
  if (!geo.spheres.has(mesh)) geo.spheres.set(mesh, boundingSphere(mesh.model, geo));
  const [centre, radius] = geo.spheres.get(mesh);
  const fwd = normalize(sub(cam.target, cam.eye));
  return dot(sub(centre, cam.eye), fwd) - radius <= cam.near ? "none" : "back";
}
function boundingSphere(M, geo) {     // Mesh.bounding_sphere: the transformed bounding box
  const pos = geo.pos, n = geo.g.vertex_count, lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < n; i++) for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], pos[3 * i + k]); hi[k] = Math.max(hi[k], pos[3 * i + k]); }
  let cmin = [Infinity, Infinity, Infinity], cmax = [-Infinity, -Infinity, -Infinity];
  const corners = [];
  for (const x of [lo[0], hi[0]]) for (const y of [lo[1], hi[1]]) for (const z of [lo[2], hi[2]]) {
    const w = [0, 1, 2].map((r) => M[4 * r] * x + M[4 * r + 1] * y + M[4 * r + 2] * z + M[4 * r + 3]);
    corners.push(w); cmin = cmin.map((v, k) => Math.min(v, w[k])); cmax = cmax.map((v, k) => Math.max(v, w[k]));
  }
  const centre = scale3(add(cmin, cmax), 0.5);
  return [centre, Math.max(...corners.map((w) => Math.sqrt(dot(sub(w, centre), sub(w, centre)))))];
}

// one draw list per frame, like plan.plan_draws
function plan(shading) {
  const cam = camera(), ls = lights(cam), aspect = W / H;
  const P = projection(cam, aspect), V = viewRotation(cam.eye, cam.target, cam.up);
  const PV = mul(P, V), negEye = translation(cam.eye.map((x) => -x));
  const block = lightBlock(ls, cam.eye);
  const anyLight = ls.some((L) => L.intensity.some((x) => x > 0));
  return DATA.meshes.map((mesh) => {
    const geo = geometry(geometryId(mesh)), mat = material(mesh.material);
    const modelRel = mul(mul(negEye, mesh.model), translation(geo.g.origin));
    const mvp = mul(PV, modelRel);
    const spec = mat.ks.some((x) => x > 0) && anyLight;
    const nz = mat.ns === 0 && S.model !== "cook-torrance";
    const sid = mesh.variants[`${shading}|${S.model}|${spec ? 1 : 0}|${nz ? 1 : 0}`];
    return { mesh, geo, mat, sid, cull: cullMode(mesh, geo, cam),
             u: { u_mvp: colMajor(mul(FLIP, mvp), 4), u_model_rel: colMajor(modelRel, 4),
                  u_normal_matrix: colMajor(inv3T(mesh.model), 3), u_mvp_screen: colMajor(mvp, 4),
                  u_ke: mat.ke, u_ka: mat.ka, u_kd: mat.kd, u_ks: mat.ks, u_ns: mat.ns,
                  u_Ia: DATA.ambient, u_roughness: mat.roughness, u_ior: mat.ior }, block };
  });
}
function setUniforms(prog, u) {
  for (const name of UNIFORMS) {
    const loc = prog.loc[name]; if (loc === null) continue;
    const v = u[name];
    if (name === "u_mvp" || name === "u_model_rel") gl.uniformMatrix4fv(loc, false, v);
    else if (name === "u_normal_matrix") gl.uniformMatrix3fv(loc, false, v);
    else if (typeof v === "number") gl.uniform1f(loc, v);
    else gl.uniform3fv(loc, new Float32Array(v));
  }
}
function drawPanel(shading, draws) {      // gl.renderer's draw: clear, depth <, front face cw, draw
  const t = colorTarget;
  gl.bindFramebuffer(gl.FRAMEBUFFER, t.fb);
  gl.viewport(0, 0, W, H);
  const bg = DATA.background;
  gl.clearColor(bg[0], bg[1], bg[2], 0.0); gl.clearDepth(1.0);
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  gl.enable(gl.DEPTH_TEST); gl.depthFunc(gl.LESS); gl.frontFace(gl.CW);
  for (const d of draws) {
    const prog = program(d.sid);
    gl.useProgram(prog.p);
    setUniforms(prog, d.u);
    if (prog.block !== gl.INVALID_INDEX) {
      gl.bindBuffer(gl.UNIFORM_BUFFER, lightUbo);
      gl.bufferData(gl.UNIFORM_BUFFER, d.block, gl.DYNAMIC_DRAW);
      gl.bindBufferBase(gl.UNIFORM_BUFFER, LIGHTS_BINDING, lightUbo);
    }
    if (d.cull === "none") gl.disable(gl.CULL_FACE); else { gl.enable(gl.CULL_FACE); gl.cullFace(d.cull === "back" ? gl.BACK : gl.FRONT); }
    if (shading === "flat") { const f = flatVao(d.geo); gl.bindVertexArray(f.vao); gl.drawArrays(gl.TRIANGLES, 0, f.count); }
    else { gl.bindVertexArray(d.geo.vao); gl.drawElements(gl.TRIANGLES, d.geo.count, gl.UNSIGNED_INT, 0); }
  }
  gl.bindVertexArray(null);
  const out = floatTargets ? new Float32Array(4 * W * H) : new Uint8Array(4 * W * H);
  gl.readPixels(0, 0, W, H, t.format, t.type, out);   // row 0 = image top (flipped drawing)
  return out;
}
function drawWire(draws) {                 // overlay mask: visible edges, flipped like the panels
  gl.bindFramebuffer(gl.FRAMEBUFFER, wireTarget.fb);
  gl.viewport(0, 0, W, H);
  gl.clearColor(0, 0, 0, 0); gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  gl.useProgram(wireProg);
  const loc = gl.getUniformLocation(wireProg, "u_mvp"), col = gl.getUniformLocation(wireProg, "u_color");
  gl.enable(gl.DEPTH_TEST); gl.disable(gl.CULL_FACE); gl.enable(gl.POLYGON_OFFSET_FILL); gl.polygonOffset(1, 1);
  gl.colorMask(false, false, false, false); gl.depthFunc(gl.LESS);
  for (const d of draws) { const w = wireVao(d.geo); gl.uniformMatrix4fv(loc, false, d.u.u_mvp); gl.bindVertexArray(w.tris); gl.drawElements(gl.TRIANGLES, w.triCount, gl.UNSIGNED_INT, 0); }
  gl.disable(gl.POLYGON_OFFSET_FILL); gl.colorMask(true, true, true, true); gl.depthFunc(gl.LEQUAL);
  gl.uniform4f(col, 1, 1, 1, 1);
  for (const d of draws) { const w = wireVao(d.geo); gl.uniformMatrix4fv(loc, false, d.u.u_mvp); gl.bindVertexArray(w.vao); gl.drawElements(gl.LINES, w.count, gl.UNSIGNED_INT, 0); }
  gl.bindVertexArray(null);
  const out = new Uint8Array(4 * W * H);
  gl.readPixels(0, 0, W, H, gl.RGBA, gl.UNSIGNED_BYTE, out);
  return out;
}

// ---------------------------------------------------------------- images and the diff
const HEAT = { lut: bytes(DATA.heat.lut), a: DATA.heat.only_a, b: DATA.heat.only_b };
function levels(px) {        // (H*W*4) floats -> {rgb: Uint8 H*W*3 levels, mask: Uint8 coverage}
  const n = W * H, rgb = new Uint8Array(3 * n), mask = new Uint8Array(n);
  const isFloat = px instanceof Float32Array;
  for (let i = 0; i < n; i++) {
    for (let k = 0; k < 3; k++) rgb[3 * i + k] = isFloat ? q8(px[4 * i + k]) : px[4 * i + k];
    mask[i] = isFloat ? (px[4 * i + 3] > 0.5) : (px[4 * i + 3] > 127);
  }
  return { rgb, mask };
}
function diffImages(a, b) {  // diff.diff's error (levels, max channel) over pixels both cover
  const n = W * H, err = new Uint8Array(n);
  let max = 0, over1 = 0, covered = 0;
  for (let i = 0; i < n; i++) {
    if (!(a.mask[i] && b.mask[i])) continue;
    covered++;
    let e = 0;
    for (let k = 0; k < 3; k++) { const d = Math.abs(a.rgb[3 * i + k] - b.rgb[3 * i + k]); if (d > e) e = d; }
    err[i] = e; if (e > max) max = e; if (e > 1) over1++;
  }
  return { err, max, over1, covered };
}
function heatImage(dif, a, b) {     // diff.heat_rgb(error, top = max, only_a, only_b)
  const n = W * H, out = new Uint8ClampedArray(4 * n), top = dif.max;
  for (let i = 0; i < n; i++) {
    let c;
    if (a.mask[i] && !b.mask[i]) c = HEAT.a;
    else if (b.mask[i] && !a.mask[i]) c = HEAT.b;
    else { const j = 3 * (256 * top + dif.err[i]); c = [HEAT.lut[j], HEAT.lut[j + 1], HEAT.lut[j + 2]]; }
    out[4 * i] = c[0]; out[4 * i + 1] = c[1]; out[4 * i + 2] = c[2]; out[4 * i + 3] = 255;
  }
  return out;
}
function srgb(c) {            // frame.linear_to_srgb (display only; readouts stay linear)
  c = c > 0 ? Math.min(c, 1) : 0;
  return c <= 0.0031308 ? 12.92 * c : 1.055 * Math.pow(c, 1 / 2.4) - 0.055;
}
function rgba(img, wire) {
  const n = W * H, out = new Uint8ClampedArray(4 * n), raw = img.raw;
  const enc = S.srgb && raw instanceof Float32Array;
  for (let i = 0; i < n; i++) {
    for (let k = 0; k < 3; k++) out[4 * i + k] = enc ? q8(srgb(raw[4 * i + k])) : img.rgb[3 * i + k];
    out[4 * i + 3] = 255;
    if (wire && wire[4 * i + 3] > 0) for (let k = 0; k < 3; k++) out[4 * i + k] = 0.55 * out[4 * i + k] + 0.45 * 255;
  }
  return out;
}
function put(id, data, w = W) {
  const c = $(id); if (c.width !== w) c.width = w; if (c.height !== H) c.height = H;
  c.getContext("2d").putImageData(new ImageData(data, w, H), 0, 0);
}

// ---------------------------------------------------------------- frame
const last = { raw: {}, readouts: null, frames: 0 };
function render() {
  const t0 = performance.now();
  const panels = S.flat ? ["flat", "gouraud", "phong"] : ["gouraud", "phong"];
  const raw = {}, img = {};
  let draws = null;
  for (const sh of panels) { const d = plan(sh); draws = d; raw[sh] = drawPanel(sh, d); }
  const wire = S.wire ? drawWire(draws) : null;
  const t1 = performance.now();
  for (const sh of panels) { img[sh] = levels(raw[sh]); img[sh].raw = raw[sh]; }
  const dif = diffImages(img.gouraud, img.phong);
  last.heat = heatImage(dif, img.gouraud, img.phong);
  put("c-heat", last.heat);
  if (S.split) {
    const g = rgba(img.gouraud, wire), p = rgba(img.phong, wire), x0 = Math.round(S.divider * W);
    for (let r = 0; r < H; r++) g.set(p.subarray(4 * (r * W + x0), 4 * (r * W + W)), 4 * (r * W + x0));
    put("c-split", g);
    $("divider").style.left = x0 + "px"; $("divider").style.height = H + "px";
  } else {
    put("c-gouraud", rgba(img.gouraud, wire)); put("c-phong", rgba(img.phong, wire));
  }
  if (S.flat) put("c-flat", rgba(img.flat, wire));
  colourBar(dif.max);
  const tris = draws.reduce((s, d) => s + d.geo.count / 3, 0);
  const t2 = performance.now();
  last.raw = raw; last.frames++;
  last.readouts = { max_levels: dif.max, over1_percent: dif.covered ? 100 * dif.over1 / dif.covered : 0,
                    over1: dif.over1, covered: dif.covered, triangles: tris,
                    gl_ms: t1 - t0, frame_ms: t2 - t0 };
  $("r-max").textContent = dif.max;
  $("r-over").textContent = last.readouts.over1_percent.toFixed(2);
  $("r-tris").textContent = tris.toLocaleString("en");
  $("r-ms").textContent = `${(t2 - t0).toFixed(1)} (GL ${(t1 - t0).toFixed(1)})`;
}
function colourBar(top) {
  const bw = Math.min(W, 256), out = new Uint8ClampedArray(4 * bw * 10);
  for (let x = 0; x < bw; x++) {
    const e = Math.round(x * top / (bw - 1)), j = 3 * (256 * top + e);
    for (let y = 0; y < 10; y++) { const o = 4 * (y * bw + x); out[o] = HEAT.lut[j]; out[o + 1] = HEAT.lut[j + 1]; out[o + 2] = HEAT.lut[j + 2]; out[o + 3] = 255; }
  }
  const c = $("c-bar"); c.width = bw; c.height = 10;
  c.getContext("2d").putImageData(new ImageData(out, bw, 10), 0, 0);
  $("bar-top").textContent = `${top} levels`;
}
let pending = false;
function schedule() { if (!pending) { pending = true; requestAnimationFrame(() => { pending = false; syncUi(); render(); }); } }

// ---------------------------------------------------------------- controls
const nsToSlider = (ns) => Math.round(100 * Math.log10(Math.max(ns, 1)));
function syncUi() {
  const m = material(init);
  $("shininess").value = nsToSlider(m.ns); $("v-shininess").textContent = (+m.ns).toPrecision(4);
  for (const k of ["ka", "kd", "ks"]) { const v = Math.max(...m[k]); $(k).value = v; $("v-" + k).textContent = v.toFixed(2); }
  $("roughness").value = m.roughness; $("v-roughness").textContent = (+m.roughness).toFixed(2);
  $("model").value = S.model; $("tess").value = S.tess;
  $("roughness").disabled = S.model !== "cook-torrance"; $("shininess").disabled = S.model === "cook-torrance";
  $("srgb").checked = S.srgb; $("wire").checked = S.wire; $("flat").checked = S.flat; $("split").checked = S.split;
  $("fig-flat").hidden = !S.flat; $("fig-split").hidden = !S.split;
  $("fig-gouraud").hidden = S.split; $("fig-phong").hidden = S.split;
}
(function setupControls() {
  const tess = $("tess");
  const own = DATA.meshes.map((m) => m.ico_level === null ? "mesh" : m.ico_level).join(" / ");
  tess.add(new Option(`scene (${own})`, "scene"));
  if (DATA.meshes.some((m) => m.icosphere)) DATA.ico_levels.forEach((l) => tess.add(new Option(`icosphere ${l} (${20 * 4 ** l} triangles)`, String(l))));
  tess.oninput = () => { S.tess = tess.value; schedule(); };
  $("shininess").oninput = (e) => { S.ns = Math.pow(10, +e.target.value / 100); schedule(); };
  for (const k of ["ka", "kd", "ks"]) $(k).oninput = (e) => { S[k] = +e.target.value; schedule(); };
  $("roughness").oninput = (e) => { S.roughness = +e.target.value; schedule(); };
  $("model").oninput = (e) => { S.model = e.target.value; schedule(); };
  $("wire").onchange = (e) => { S.wire = e.target.checked; schedule(); };
  $("srgb").onchange = (e) => { S.srgb = e.target.checked; schedule(); };
  $("flat").onchange = (e) => { S.flat = e.target.checked; schedule(); };
  $("split").onchange = (e) => { S.split = e.target.checked; schedule(); };
  $("reset").onclick = () => { S = defaults(); schedule(); };
  let drag = null;
  for (const id of ["c-gouraud", "c-phong", "c-heat", "c-flat", "c-split"]) {
    const c = $(id);
    c.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY, light: e.shiftKey || document.querySelector("input[name=drag]:checked").value === "light" }; c.setPointerCapture(e.pointerId); });
    c.addEventListener("pointermove", (e) => {
      if (!drag) return;
      const dx = (e.clientX - drag.x) / W * Math.PI, dy = (e.clientY - drag.y) / H * Math.PI;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.light) { S.lyaw += dx; S.lpitch += dy; } else { S.yaw -= dx; S.pitch += dy; }
      schedule();
    });
    c.addEventListener("pointerup", () => { drag = null; });
    c.addEventListener("wheel", (e) => { e.preventDefault(); S.zoom = Math.max(0.2, Math.min(5, S.zoom * Math.pow(1.001, e.deltaY))); schedule(); }, { passive: false });
  }
  const div = $("divider");
  let dd = false;
  div.addEventListener("pointerdown", (e) => { dd = true; div.setPointerCapture(e.pointerId); e.stopPropagation(); });
  div.addEventListener("pointermove", (e) => { if (!dd) return; const r = $("c-split").getBoundingClientRect(); S.divider = Math.max(0, Math.min(1, (e.clientX - r.left) / r.width)); schedule(); });
  div.addEventListener("pointerup", () => { dd = false; });
})();

// ---------------------------------------------------------------- API for tests and notebooks
function b64of(typed) {
  const u = new Uint8Array(typed.buffer, typed.byteOffset, typed.byteLength);
  let s = "";
  for (let i = 0; i < u.length; i += 0x8000) s += String.fromCharCode.apply(null, u.subarray(i, i + 0x8000));
  return btoa(s);
}
window.glshadeView = {
  info: { webgl2: true, renderer: rendererName, version: gl.getParameter(gl.VERSION),
          float_targets: floatTargets, size: [W, H] },
  errors,
  defaultModel: DATA.specular_model,
  set(changes) { Object.assign(S, changes); syncUi(); render(); return this.readouts(); },
  state() { return JSON.parse(JSON.stringify(Object.assign({}, S, {
    camera: camera(), lights: lights(camera()),
    materials: DATA.meshes.map((m) => material(m.material)),
    geometries: DATA.meshes.map((m) => geometryId(m)) }))); },
  readouts() { return last.readouts; },
  frames() { return last.frames; },
  render() { syncUi(); render(); return last.readouts; },
  // RGBA of a panel as base64: float32 (RGBA32F target) or uint8, row 0 = top
  panel(name) { const p = last.raw[name]; return p ? { dtype: p instanceof Float32Array ? "f4" : "u1", data: b64of(p) } : null; },
  shaderSources() { return DATA.shaders; },
  // the heat-map panel's RGBA8 pixels as base64 (what the |G-P| canvas shows), row 0 = top
  heat() { return b64of(last.heat); },
};
syncUi();
render();
document.body.dataset.ready = "1";
})();
