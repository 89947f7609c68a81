// glshade view, part 3 of 3 (view.js): the controls' state, the images, |G - P| and its heat-map
// exactly as glshade.diff computes them (8-bit levels, sRGB with the sRGB box ticked as by
// default, else linear; max channel; pixels both panels cover),
// the readouts, the input handlers, and window.glshadeView (the API the tests drive).

// ---------------------------------------------------------------- state
const init = DATA.meshes[0] ? DATA.meshes[0].material : { ns: 32, ka: [0.1, 0.1, 0.1], kd: [0.6, 0.6, 0.6], ks: [0.3, 0.3, 0.3], roughness: 0.3 };
function defaults() {
  return { tess: "scene", ns: null, ka: null, kd: null, ks: null, roughness: null,
           model: DATA.specular_model, yaw: 0, pitch: 0, zoom: 1, lyaw: 0, lpitch: 0,
           wire: false, flat: false, split: false, divider: 0.5, srgb: true };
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
// ---------------------------------------------------------------- images and the diff
const HEAT = { lut: bytes(DATA.heat.lut), a: DATA.heat.only_a, b: DATA.heat.only_b };
function levels(px) {        // (H*W*4) floats -> {rgb: Uint8 H*W*3 levels, mask: Uint8 coverage}
  const n = W * H, rgb = new Uint8Array(3 * n), mask = new Uint8Array(n);
  const isFloat = px instanceof Float32Array, enc = S.srgb && isFloat;   // gs.quantize(c, srgb)
  for (let i = 0; i < n; i++) {
    for (let k = 0; k < 3; k++) rgb[3 * i + k] = enc ? q8(srgb(px[4 * i + k])) : isFloat ? q8(px[4 * i + k]) : px[4 * i + k];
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
function rgba(img, wire) {
  const n = W * H, out = new Uint8ClampedArray(4 * n);
  for (let i = 0; i < n; i++) {
    for (let k = 0; k < 3; k++) out[4 * i + k] = img.rgb[3 * i + k];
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
  last.raw = raw; last.wire = wire; last.frames++;
  last.readouts = { max_levels: dif.max, over1_percent: dif.covered ? 100 * dif.over1 / dif.covered : 0,
                    over1: dif.over1, covered: dif.covered, triangles: tris,
                    levels: S.srgb && raw.gouraud instanceof Float32Array ? "sRGB" : "linear",
                    gl_ms: t1 - t0, frame_ms: t2 - t0 };
  $("r-max").textContent = dif.max;
  for (const id of ["r-levels", "heat-levels"]) $(id).textContent = last.readouts.levels;
  $("r-covered").textContent = dif.covered.toLocaleString("en");
  $("r-over1").textContent = dif.over1.toLocaleString("en");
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
  $("bar-top").textContent = `${top} ${S.srgb ? "sRGB" : "linear"} levels`;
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
    geometries: DATA.meshes.map((m) => geometryId(m)),
    culls: plan("phong").map((d) => d.cull) }))); },
  readouts() { return last.readouts; },
  frames() { return last.frames; },
  render() { syncUi(); render(); return last.readouts; },
  // RGBA of a panel as base64: float32 (RGBA32F target) or uint8, row 0 = top
  panel(name) { const p = last.raw[name]; return p ? { dtype: p instanceof Float32Array ? "f4" : "u1", data: b64of(p) } : null; },
  shaderSources() { return DATA.shaders; },
  // the wireframe overlay's coverage (row 0 = top) as 0 / 1 per pixel, or null when it is off
  wireMask() { const w = last.wire; return w ? Array.from({ length: W * H }, (_, i) => (w[4 * i + 3] > 0 ? 1 : 0)) : null; },
  // the heat-map panel's RGBA8 pixels as base64 (what the |G-P| canvas shows), row 0 = top
  heat() { return b64of(last.heat); },
};
syncUi();
render();
document.body.dataset.ready = "1";
