// glshade view, part 2 of 3 (draw.js): WebGL2 with glshade's own GLSL (converted to GLSL ES
// 3.00 by glshade/view/shaders.py; no shader text lives here except the wireframe overlay).
// Everything follows what glshade's GL backend uploads (glshade/gl/programs.py uniform_values,
// glshade/plan/lightset.py light_block, glshade/plan/transforms.py mesh_transform,
// glshade/gl/upload.py): mesh-local float32 positions (float64 minus origin), float64-composed
// matrices rounded once to float32, eye-relative light positions, the flipped framebuffer
// (row 0 = top, front faces clockwise), an RGBA32F target cleared to (background, 0).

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
const ATTRIBS = ["in_position", "in_normal", "in_centroid", "in_color", "in_uv", "in_uv_tangent"];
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
    gl.useProgram(p);       // map samplers on gl.map_textures.MAP_UNITS, as gl.programs sets them
    for (const [name, unit] of Object.entries(MAP_UNITS)) {
      const s = gl.getUniformLocation(p, `u_${name}`);
      if (s !== null) gl.uniform1i(s, unit);
    }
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
  const uv = g.uvs ? f32(g.uvs) : null;
  if (uv) attrib(4, uv, 2);
  if (g.uv_tangents) attrib(5, f32(g.uv_tangents), 4);
  const ib = gl.createBuffer(); gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ib);
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, idx, gl.STATIC_DRAW);
  gl.bindVertexArray(null);
  geoCache[id] = { g, pos, local, idx, vao, col, uv, count: idx.length, flatVao: null, wire: null };
  return geoCache[id];
}
function attrib(loc, data, size = 3) {
  const b = gl.createBuffer(); gl.bindBuffer(gl.ARRAY_BUFFER, b);
  gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
  gl.enableVertexAttribArray(loc); gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 0, 0);
}
function flatVao(geo) {     // gl/upload.py flat buffers: corners, face normal, face centroid (corner uvs)
  if (geo.flatVao) return geo.flatVao;
  const F = geo.idx.length / 3, P = new Float32Array(9 * F), N = new Float32Array(9 * F), C = new Float32Array(9 * F);
  const K = geo.col ? new Float32Array(9 * F) : null, T = geo.uv ? new Float32Array(6 * F) : null;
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
      if (T) for (let k = 0; k < 2; k++) T[6 * f + 2 * c + k] = geo.uv[2 * vi + k];
    });
  }
  const vao = gl.createVertexArray(); gl.bindVertexArray(vao);
  attrib(0, P); attrib(1, N); attrib(2, C);
  if (K) attrib(3, K);
  if (T) attrib(4, T, 2);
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

// material maps like gl.map_textures.MapTextures: one texture per embedded map, uploaded on
// first use with the levels glshade computed (rows already bottom-up), its wrap and filter
const MAP_UNITS = DATA.map_units;   // gl.map_textures.MAP_UNITS
const floatLinear = !!gl.getExtension("OES_texture_float_linear");
const texCache = {};
function mapTexture(id) {
  if (texCache[id]) return texCache[id];
  const t = DATA.textures[id];
  const fmt = { SRGB8_ALPHA8: [gl.SRGB8_ALPHA8, gl.UNSIGNED_BYTE], RGBA8: [gl.RGBA8, gl.UNSIGNED_BYTE],
                RGBA32F: [gl.RGBA32F, gl.FLOAT] }[t.format];
  if (t.format === "RGBA32F" && t.filter !== "nearest" && !floatLinear)
    fail(`texture '${t.name}' is float (RGBA32F) with ${t.filter} filtering, which needs the WebGL2 extension OES_texture_float_linear; this browser lacks it (use 8-bit texels, or filter "nearest")`);
  const tex = gl.createTexture();
  gl.activeTexture(gl.TEXTURE0); gl.bindTexture(gl.TEXTURE_2D, tex);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4); gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
  t.levels.forEach((lv, k) => {
    const b = bytes(lv.texels), data = fmt[1] === gl.FLOAT ? new Float32Array(b.buffer) : b;
    gl.texImage2D(gl.TEXTURE_2D, k, fmt[0], lv.width, lv.height, 0, gl.RGBA, fmt[1], data);
  });
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_BASE_LEVEL, 0);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAX_LEVEL, t.levels.length - 1);
  const nearest = t.filter === "nearest";
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, nearest ? gl.NEAREST : t.levels.length > 1 ? gl.LINEAR_MIPMAP_LINEAR : gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, nearest ? gl.NEAREST : gl.LINEAR);
  const wrap = { repeat: gl.REPEAT, clamp: gl.CLAMP_TO_EDGE, mirror: gl.MIRRORED_REPEAT }[t.wrap];
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, wrap); gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, wrap);
  gl.bindTexture(gl.TEXTURE_2D, null);
  texCache[id] = tex;
  return tex;
}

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
  if (!geo.g.closed || DATA.two_sided || mesh.two_sided) return "none";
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
    for (const [name, tid] of Object.entries(d.mesh.maps || {})) {
      const tex = mapTexture(tid);     // (an upload binds unit 0)
      gl.activeTexture(gl.TEXTURE0 + MAP_UNITS[name]); gl.bindTexture(gl.TEXTURE_2D, tex);
    }
    gl.activeTexture(gl.TEXTURE0);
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
