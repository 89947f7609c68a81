// glshade view, part 1 of 3 (core.js, then draw.js, then view.js; glshade/view/page.py joins
// them, in that order, inside one function scope of the page's only script): the embedded
// data, float64 matrix maths as glshade/plan/transforms.py composes it, and frame.quantize /
// frame.linear_to_srgb.  Plain JavaScript, no build step, no library, no network access.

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

function srgb(c) {            // frame.linear_to_srgb (the sRGB box: images, readouts, heat-map)
  c = c > 0 ? Math.min(c, 1) : 0;
  return c <= 0.0031308 ? 12.92 * c : 1.055 * Math.pow(c, 1 / 2.4) - 0.055;
}
