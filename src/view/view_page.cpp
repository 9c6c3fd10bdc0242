// The view page (view/view_page.h). The HTML and its script are below; the data go into
// <script type="application/octet-stream"> elements as base64, decoded once in the page.
//
// The disk's marked radius: per path sample the C++ side sends the face's unit normal
// n_f and its frame's x-axis e_f (geometry/face_frames.h: the first edge), and psi in that
// frame (docs/model.md section 6: psi is the marked radius's angle in the face frame),
// reduced mod 2 pi, with psi of the next sample expressed in the same frame (plus the
// angle of the next frame's x-axis in this one, the 2 pi branch chosen nearest to the
// spin rate seen so far). The page interpolates psi linearly over each interval in the
// interval's first frame: exact inside a face (psi grows at omega_a there), continuous up
// to the small tilt between faces across a crossing.
#include "view/view_page.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <bit>
#include <numbers>

#include "core/error.h"
#include "geometry/curvature.h"
#include "geometry/curvature_summary.h"
#include "geometry/face_frames.h"
#include "io/export.h"
#include "reconstruction/jet_curvature.h"
#include "view/three_embed.h"

namespace gg::view {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
// The typed arrays are sent in the byte order of the machine that writes them, read as
// little-endian by every browser platform.
static_assert(std::endian::native == std::endian::little, "the view page sends little-endian arrays");

const char* const kPageHead = R"GGHTML(<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>gyrogauss view: loading</title>
<style>
html,body{margin:0;height:100%;overflow:hidden;background:#eef0f3;font:13px/1.35 system-ui,sans-serif;color:#222}
#c{position:absolute;left:0;top:0;width:100%;height:100%;display:block}
.panel{position:absolute;background:rgba(255,255,255,.88);border-radius:6px;padding:6px 9px;box-shadow:0 1px 3px rgba(0,0,0,.2)}
#info{left:10px;top:10px;max-width:45%}
#info b{font-size:14px}
#legend{right:10px;top:10px;display:flex;gap:6px;align-items:stretch}
#bar{width:18px;height:180px;background:linear-gradient(to top,#0000ff,#ffffff,#ff0000);border:1px solid #888}
#ticks{display:flex;flex-direction:column;justify-content:space-between;font-variant-numeric:tabular-nums}
#ui{left:10px;right:10px;bottom:10px;display:flex;gap:10px;align-items:center}
#ui input[type=range]{flex:1}
#time{font-variant-numeric:tabular-nums;min-width:15em}
.sw{display:inline-block;width:14px;height:6px;margin-right:4px;vertical-align:middle}
</style>
<script>
// Errors of any kind end up in #gg-errors and in the title, where a headless browser's
// --dump-dom sees them (tests/browser/view_test.py).
window.ggErrors = [];
function ggError(msg) {
  window.ggErrors.push(String(msg));
  const el = document.getElementById('gg-errors');
  if (el) el.textContent = window.ggErrors.join('\n');
  document.title = 'gyrogauss view: error: ' + String(msg).slice(0, 200);
}
window.addEventListener('error', e => ggError((e.message || 'error') + (e.filename ? ' at ' + e.filename.slice(0, 60) + ':' + e.lineno : '')), true);
window.addEventListener('unhandledrejection', e => ggError('unhandled rejection: ' + (e.reason && e.reason.stack || e.reason)));
{ const ce = console.error.bind(console); console.error = (...a) => { ggError(a.join(' ')); ce(...a); }; }
</script>
)GGHTML";

const char* const kPageBody = R"GGHTML(</head><body>
<canvas id="c"></canvas>
<div id="info" class="panel"></div>
<div id="legend" class="panel" hidden><div id="bar"></div><div id="ticks"></div></div>
<div id="ui" class="panel" hidden><button id="play" type="button">pause</button>
<input id="slider" type="range" min="0" max="10000" step="1" value="0"><span id="time"></span></div>
<pre id="gg-errors" hidden></pre>
<pre id="gg-probe" hidden></pre>
<pre id="gg-snap" hidden></pre>
)GGHTML";

const char* const kPageScript = R"GGJS(
<script type="module">
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
const t_start = performance.now();
const meta = JSON.parse(document.getElementById('gg-meta').textContent);
function bytes(id) {
  const el = document.getElementById(id);
  const s = atob(el.textContent.trim());
  el.textContent = '';  // the base64 text is not needed again: free it
  const n = s.length, b = new Uint8Array(n);
  for (let i = 0; i < n; ++i) b[i] = s.charCodeAt(i);
  return b;
}
const f32 = id => new Float32Array(bytes(id).buffer);
const f64 = id => new Float64Array(bytes(id).buffer);
const u32 = id => new Uint32Array(bytes(id).buffer);
const params = new URLSearchParams(location.search + '&' + location.hash.slice(1));
const vec = (s, d) => { if (!s) return d; const v = s.split(',').map(Number); return v.length === 3 && v.every(Number.isFinite) ? new THREE.Vector3(...v) : d; };

THREE.ColorManagement.enabled = false;  // the colours are the map's sRGB bytes, shown as they are
const canvas = document.getElementById('c');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setSize(window.innerWidth, window.innerHeight, false);
renderer.setClearColor(0xeef0f3, 1);
const scene = new THREE.Scene();
const world = new THREE.Group();  // positions are sent relative to the bounding box's centre
world.position.set(...meta.center);
scene.add(world);

// The mesh: flat-coloured by the vertex colours, lit by a head light (|n . view|).
const geo = new THREE.BufferGeometry();
geo.setAttribute('position', new THREE.BufferAttribute(f32('gg-positions'), 3));
geo.setIndex(new THREE.BufferAttribute(u32('gg-indices'), 1));
geo.computeVertexNormals();
if (meta.color) geo.setAttribute('color', new THREE.BufferAttribute(bytes('gg-colors'), 3, true));
const shade = `
precision highp float;
varying vec3 vC; varying vec3 vN;
void main() { float l = 0.45 + 0.55 * abs(normalize(vN).z); gl_FragColor = vec4(vC * l, 1.0); }`;
const meshMat = new THREE.ShaderMaterial({
  vertexShader: `
varying vec3 vC; varying vec3 vN;
${meta.color ? 'attribute vec3 color;' : ''}
void main() { vC = ${meta.color ? 'color' : 'vec3(0.82)'}; vN = normalMatrix * normal;
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0); }`,
  fragmentShader: shade, side: THREE.DoubleSide,
  polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 });
world.add(new THREE.Mesh(geo, meshMat));

// Paths: ribbons lifted off the faces along their normals.
const diag = meta.diagonal, lift = 0.002 * diag, halfWidth = meta.path_half_width;
const paths = meta.paths.map((p, k) => ({
  name: p.name, n: p.samples, color: p.color,
  P: f32(`gg-path${k}-p`), N: f32(`gg-path${k}-n`), E: f32(`gg-path${k}-e`),
  A: f32(`gg-path${k}-a`), B: f32(`gg-path${k}-b`), T: f64(`gg-path${k}-t`) }));
const v3 = (a, i) => new THREE.Vector3(a[3 * i], a[3 * i + 1], a[3 * i + 2]);
for (const p of paths) {
  if (p.n < 2) continue;
  const pos = new Float32Array(p.n * 6), idx = [];
  let side = new THREE.Vector3(1, 0, 0);
  for (let i = 0; i < p.n; ++i) {
    const x = v3(p.P, i), n = v3(p.N, i);
    const d = v3(p.P, Math.min(i + 1, p.n - 1)).sub(v3(p.P, Math.max(i - 1, 0)));
    const s = new THREE.Vector3().crossVectors(n, d);
    if (s.lengthSq() > 1e-30) side = s.normalize();
    const c = x.addScaledVector(n, lift);
    pos.set([c.x + halfWidth * side.x, c.y + halfWidth * side.y, c.z + halfWidth * side.z,
             c.x - halfWidth * side.x, c.y - halfWidth * side.y, c.z - halfWidth * side.z], 6 * i);
    if (i + 1 < p.n) idx.push(2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 1, 2 * i + 3, 2 * i + 2);
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setIndex(idx);
  world.add(new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: p.color, side: THREE.DoubleSide })));
}

// The disk on the first path: a dark disk in the tangent plane, its marked radius yellow.
const disk = new THREE.Group();
disk.matrixAutoUpdate = false;
const R = meta.disk_radius;
disk.add(new THREE.Mesh(new THREE.CircleGeometry(R, 64), new THREE.MeshBasicMaterial({ color: 0x1a1a1a, side: THREE.DoubleSide })));
const ring = new THREE.Mesh(new THREE.RingGeometry(0.86 * R, R, 64), new THREE.MeshBasicMaterial({ color: 0xffffff, side: THREE.DoubleSide }));
ring.position.z = 0.001 * R; disk.add(ring);
const marker = new THREE.Mesh(new THREE.PlaneGeometry(0.95 * R, 0.2 * R), new THREE.MeshBasicMaterial({ color: 0xffd200, side: THREE.DoubleSide }));
marker.position.set(0.475 * R, 0, 0.002 * R); disk.add(marker);
const first = paths.length ? paths[0] : null;
if (first) world.add(disk);

// The disk at time t: position and normal interpolated, psi linear in the interval's frame.
function diskAt(t) {
  const p = first, T = p.T;
  let lo = 0, hi = p.n - 1;
  if (t <= T[0]) hi = 0; else if (t >= T[p.n - 1]) lo = hi; else {
    while (hi - lo > 1) { const m = (lo + hi) >> 1; if (T[m] <= t) lo = m; else hi = m; }
  }
  const i = lo, j = hi, s = j > i && T[j] > T[i] ? (t - T[i]) / (T[j] - T[i]) : 0;
  const x = v3(p.P, i).lerp(v3(p.P, j), s), n = v3(p.N, i).lerp(v3(p.N, j), s).normalize();
  const e = v3(p.E, i); e.addScaledVector(n, -e.dot(n)).normalize();
  const f = new THREE.Vector3().crossVectors(n, e);
  const psi = p.A[i] + s * (p.B[i] - p.A[i]);
  const u = e.clone().multiplyScalar(Math.cos(psi)).addScaledVector(f, Math.sin(psi));
  const w = new THREE.Vector3().crossVectors(n, u);
  // Lifted by a quarter of its radius: its rim stays above a curved or rough surface.
  x.addScaledVector(n, 2.5 * lift + 0.25 * R);
  disk.matrix.makeBasis(u, w, n).setPosition(x);
  disk.matrixWorldNeedsUpdate = true;
  return { x, i };
}

// Camera: the bounding sphere in view, from the direction `view=X,Y,Z` (default oblique), `up=X,Y,Z`.
const camera = new THREE.PerspectiveCamera(35, window.innerWidth / window.innerHeight, diag * 1e-3, diag * 20);
camera.up.copy(vec(params.get('up'), new THREE.Vector3(...meta.up)).normalize());
const dir = vec(params.get('view'), new THREE.Vector3(...meta.view)).normalize();
const centre = new THREE.Vector3(...meta.center);
const zoom = Number(params.get('zoom')) > 0 ? Number(params.get('zoom')) : 1;
const fitR = meta.radius;
const fov = THREE.MathUtils.degToRad(camera.fov), aspect = camera.aspect;
const dist = 1.12 * fitR / Math.sin(0.5 * Math.min(fov, 2 * Math.atan(Math.tan(0.5 * fov) * aspect))) / zoom;
camera.position.copy(centre).addScaledVector(dir, dist);
camera.lookAt(centre);
const controls = new OrbitControls(camera, canvas);
controls.target.copy(centre);
controls.enableDamping = false;
controls.update();

// Info, legend, controls.
const info = document.getElementById('info');
const esc = s => String(s).replace(/[&<>]/g, c => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;' }[c]));
info.innerHTML = `<b>${esc(meta.title)}</b><br>${meta.vertices.toLocaleString('en')} vertices, ${meta.faces.toLocaleString('en')} faces` +
  (meta.color ? `<br>colour: ${esc(meta.color_label)}, K from ${meta.K_min.toPrecision(4)} to ${meta.K_max.toPrecision(4)}` : '') +
  paths.map(p => `<br><span class="sw" style="background:${p.color}"></span>${esc(p.name)}: ${p.n.toLocaleString('en')} samples`).join('') +
  (first ? '<br><small>disk: dark, its marked radius yellow (turns with psi)</small>' : '') +
  '<br><small>drag: orbit; wheel: zoom; right-drag: pan; space: play/pause</small>';
if (meta.color) {
  document.getElementById('legend').hidden = false;
  const r = meta.range, fmt = x => (Math.abs(x) < 1e-300 ? '0' : x.toPrecision(3));
  document.getElementById('ticks').innerHTML = [r, r / 2, 0, -r / 2, -r].map(x => `<span>${fmt(x)}</span>`).join('') ;
  document.getElementById('ticks').title = 'K (clamped outside the range)';
}
const t0 = first ? first.T[0] : 0, t1 = first ? first.T[first.n - 1] : 0;
const period = Number(params.get('period')) > 0 ? Number(params.get('period')) : 20;  // seconds of animation for the whole path
const frozen = params.has('t');
let playing = !!first && !frozen, simT = frozen ? Math.min(Math.max(parseFloat(params.get('t')), t0), t1) : t0;
if (!Number.isFinite(simT)) simT = t0;
const slider = document.getElementById('slider'), playBtn = document.getElementById('play'), timeEl = document.getElementById('time');
if (first) document.getElementById('ui').hidden = false;
function showTime() {
  timeEl.textContent = `t = ${simT.toPrecision(6)} of ${t1.toPrecision(6)}`;
  slider.value = t1 > t0 ? Math.round(10000 * (simT - t0) / (t1 - t0)) : 0;
  playBtn.textContent = playing ? 'pause' : 'play';
}
playBtn.onclick = () => { playing = !playing; last = performance.now(); showTime(); };
slider.oninput = () => { simT = t0 + (t1 - t0) * slider.value / 10000; render(); };
window.addEventListener('keydown', e => { if (e.code === 'Space') { e.preventDefault(); playBtn.onclick(); } });
window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight; camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight, false); render();
});
controls.addEventListener('change', () => render());

let diskState = null;
function render() {
  if (first) diskState = diskAt(simT);
  renderer.render(scene, camera);
  showTime();
}
let last = performance.now();
function tick(now) {
  // A frame's timestamp is when the frame began, which can precede the performance.now()
  // that set `last` (at load, or at a press of play): the clock never steps back (it once
  // showed t = -0.039 on the first frame).
  const dt = Math.max(0, now - last);
  if (playing && t1 > t0) {
    simT += dt / 1000 / period * (t1 - t0);
    if (simT > t1) simT = t0 + (simT - t1) % (t1 - t0);
    render();
  }
  last = now;
  requestAnimationFrame(tick);
}

render();
const gl = renderer.getContext();
gl.finish();
const firstFrameMs = performance.now();
document.body.dataset.firstFrameMs = firstFrameMs.toFixed(0);
document.body.dataset.setupMs = (firstFrameMs - t_start).toFixed(0);

// Test hooks (tests/browser/view_test.py): with `snap`, for each time of `t=T1,T2,...` the
// canvas as a PNG data URL (one per line in #gg-snap) and, with `probe=X,Y,Z;...`, the
// screen positions (CSS pixels) of the disk, of 60 path samples and of the probe points,
// each with whether the mesh hides it (ray cast), as a JSON list in #gg-probe.
function probeNow() {
  const W = canvas.clientWidth, H = canvas.clientHeight;
  const ray = new THREE.Raycaster();
  const meshObj = world.children[0];
  const screen = wp => { const q = wp.clone().project(camera); return [(q.x + 1) / 2 * W, (1 - q.y) / 2 * H, q.z]; };
  const visible = wp => {
    const d = wp.clone().sub(camera.position), len = d.length();
    ray.set(camera.position, d.normalize()); ray.far = len * (1 - 1e-3);
    return ray.intersectObject(meshObj, false).length === 0;
  };
  const worldOf = (a, i, lf) => world.localToWorld(v3(a.P, i).addScaledVector(v3(a.N, i), lf));
  const out = { t: simT, width: W, height: H, points: [], path: [] };
  if (diskState) {
    const w = world.localToWorld(diskState.x.clone()), d = screen(w);
    const right = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 0);
    const e = screen(w.clone().addScaledVector(right, R));
    out.disk = d.concat([visible(w)]);
    out.disk_radius_px = Math.hypot(e[0] - d[0], e[1] - d[1]);
  }
  for (const s of (params.get('probe') || '').split(';').filter(Boolean)) {
    const v = vec(s, null); if (!v) continue;
    out.points.push(screen(v).concat([visible(v.clone().add(v.clone().sub(camera.position).normalize().multiplyScalar(-lift)))]));
  }
  if (first) for (let k = 0; k < 60; ++k) {
    const i = Math.round(k * (first.n - 1) / 59), w = worldOf(first, i, 2 * lift);
    out.path.push(screen(w).concat([visible(worldOf(first, i, 3 * lift))]));
  }
  return out;
}
if (params.has('snap') || params.has('probe')) {
  const times = frozen ? String(params.get('t')).split(',').map(Number).filter(Number.isFinite) : [simT];
  const snaps = [], probes = [];
  for (const t of times.length ? times : [simT]) {
    simT = Math.min(Math.max(t, t0), t1);
    render();
    if (params.has('snap')) snaps.push(canvas.toDataURL('image/png'));
    probes.push(probeNow());
  }
  simT = probes[0].t;
  render();
  document.getElementById('gg-snap').textContent = snaps.join('\n');
  document.getElementById('gg-probe').textContent = JSON.stringify(probes);
}
if (!window.ggErrors.length) document.title = 'gyrogauss view: ready';
requestAnimationFrame(tick);
</script>
)GGJS";

struct Rgb {
  std::uint8_t r, g, b;
};

const char* kPathColors[] = {"#00a63e", "#111111", "#e69f00", "#8a2be2", "#00a3c4", "#d4006a"};

void append_data(std::string& html, const std::string& id, const void* data, std::size_t bytes) {
  html += "<script type=\"application/octet-stream\" id=\"" + id + "\">";
  html += base64_encode(data, bytes);
  html += "</script>\n";
}

std::string data_url_js(std::string_view src) {
  return "data:text/javascript;base64," + base64_encode(src.data(), src.size());
}

}  // namespace

std::string base64_encode(const void* data, std::size_t n) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string s;
  s.resize((n + 2) / 3 * 4);
  char* o = s.data();
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    const std::uint32_t v = (std::uint32_t(p[i]) << 16) | (std::uint32_t(p[i + 1]) << 8) | p[i + 2];
    *o++ = k[v >> 18];
    *o++ = k[(v >> 12) & 63];
    *o++ = k[(v >> 6) & 63];
    *o++ = k[v & 63];
  }
  if (i < n) {
    std::uint32_t v = std::uint32_t(p[i]) << 16;
    if (i + 1 < n) v |= std::uint32_t(p[i + 1]) << 8;
    *o++ = k[v >> 18];
    *o++ = k[(v >> 12) & 63];
    *o++ = i + 1 < n ? k[(v >> 6) & 63] : '=';
    *o++ = '=';
  }
  return s;
}

void require_three() {
  if (three_module_source().empty() || orbit_controls_source().empty())
    throw InputError("this gyrogauss was built without three.js (tools/view/node_modules/three was not installed when "
                     "it was built): run tools/setup.sh (it runs npm ci in tools/view), then rebuild");
}

std::vector<double> view_vertex_curvature(const HalfedgeMesh& mesh, const ViewOptions& o) {
  Curvature c = compute_curvature(mesh, {});
  if (o.jet_method) apply_jet_curvature(fit_vertex_jets(mesh, o.jets), c);
  return std::move(c.curvature_density);
}

// The rule of `curvature -o`: the symmetric range of geometry/curvature_summary.h.
double view_colour_range(const HalfedgeMesh& mesh, const std::vector<double>& k) {
  return symmetric_colour_range(mesh, k);
}

std::string view_page_html(const HalfedgeMesh& mesh, const std::vector<ViewPath>& paths, const ViewOptions& o) {
  require_three();
  const Index nv = mesh.num_vertices(), nf = mesh.num_faces();
  for (const ViewPath& p : paths)
    for (std::size_t i = 0; i < p.samples.size(); ++i)
      if (p.samples[i].face >= nf)
        throw InputError(p.name + ": sample " + std::to_string(i) + ": face " + std::to_string(p.samples[i].face) +
                         " out of range: the mesh has " + std::to_string(nf) + " faces (is the path from another mesh?)");
  // The frame of the picture: the bounding box of the vertices the faces use (a file's
  // unreferenced vertices do not move it), its diagonal (the scale of the disk and the
  // ribbons), the largest distance from its centre (the camera's fit).
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (Index v = 0; v < nv; ++v)
    if (!mesh.is_isolated_vertex(v)) {
      const Vec3& p = mesh.position(v);
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
  if (nf == 0) lo = hi = Vec3{};
  const Vec3 centre = 0.5 * (lo + hi);
  const double diagonal = std::max(norm(hi - lo), 1e-300);
  double radius = 0;
  for (Index v = 0; v < nv; ++v)
    if (!mesh.is_isolated_vertex(v)) radius = std::max(radius, norm(mesh.position(v) - centre));

  nlohmann::json meta = {{"title", o.title},
                         {"vertices", nv},
                         {"faces", nf},
                         {"center", {centre.x, centre.y, centre.z}},
                         {"diagonal", diagonal},
                         {"radius", std::max(radius, 1e-300)},
                         {"disk_radius", o.disk_radius * diagonal},
                         {"path_half_width", 0.0035 * diagonal},
                         {"view", {1.0, -1.3, 0.9}},
                         {"up", {0.0, 0.0, 1.0}},
                         {"color", o.color == ViewColor::curvature},
                         {"three", std::string(three_version())}};
  std::vector<float> pos(3 * std::size_t(nv));
  for (Index v = 0; v < nv; ++v) {
    const Vec3 p = mesh.position(v) - centre;
    pos[3 * v] = float(p.x), pos[3 * v + 1] = float(p.y), pos[3 * v + 2] = float(p.z);
  }
  std::vector<std::uint32_t> idx(3 * std::size_t(nf));
  for (Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) idx[3 * std::size_t(f) + c] = mesh.triangle(f)[c];
  std::vector<std::uint8_t> colours;
  if (o.color == ViewColor::curvature) {
    const std::vector<double> k = view_vertex_curvature(mesh, o);
    const double range = view_colour_range(mesh, k);
    double kmin = 0, kmax = 0;
    bool any = false;
    colours.resize(3 * std::size_t(nv));
    for (Index v = 0; v < nv; ++v) {
      const auto c = diverging_color(k[v], range);
      std::memcpy(&colours[3 * std::size_t(v)], c.data(), 3);
      if (mesh.is_isolated_vertex(v)) continue;
      kmin = any ? std::min(kmin, k[v]) : k[v];
      kmax = any ? std::max(kmax, k[v]) : k[v];
      any = true;
    }
    meta["range"] = range;
    meta["K_min"] = kmin;
    meta["K_max"] = kmax;
    meta["color_label"] = o.jet_method ? "K of the vertex jets" : "K = angle defect / vertex area";
  }

  const FaceFrames frames = paths.empty() ? FaceFrames{} : FaceFrames::build(mesh);
  // The side the ribbons and the disk are lifted to: the outside. A mesh oriented inward
  // (negative signed volume, as some scans are) sends -n_f, and -psi with it: the marked
  // radius cos psi e + sin psi (n x e) is the same vector.
  double volume6 = 0;
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = mesh.triangle(f);
    volume6 += dot(mesh.position(t[0]) - centre, cross(mesh.position(t[1]) - centre, mesh.position(t[2]) - centre));
  }
  const double side = volume6 < 0 ? -1.0 : 1.0;
  meta["inward"] = volume6 < 0;
  std::string data;
  nlohmann::json jpaths = nlohmann::json::array();
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const std::vector<PathSample>& all = paths[k].samples;
    std::vector<std::size_t> keep;
    const std::size_t stride =
        all.size() > o.max_path_samples ? (all.size() + o.max_path_samples - 1) / o.max_path_samples : 1;
    for (std::size_t i = 0; i < all.size(); i += stride) keep.push_back(i);
    if (!all.empty() && keep.back() != all.size() - 1) keep.push_back(all.size() - 1);
    const std::size_t n = keep.size();
    std::vector<float> P(3 * n), N(3 * n), E(3 * n), A(n), B(n);
    std::vector<double> T(n);
    double rate = 0;  // psi's rate seen in the last interval inside one face
    for (std::size_t q = 0; q < n; ++q) {
      const PathSample& s = all[keep[q]];
      const Vec3 p = s.position - centre, nn = side * frames.normal(s.face), e = frames.x_axis(s.face);
      for (int c = 0; c < 3; ++c) {
        P[3 * q + c] = float(c == 0 ? p.x : c == 1 ? p.y : p.z);
        N[3 * q + c] = float(c == 0 ? nn.x : c == 1 ? nn.y : nn.z);
        E[3 * q + c] = float(c == 0 ? e.x : c == 1 ? e.y : e.z);
      }
      T[q] = s.t;
      const double base = kTwoPi * std::floor(s.psi / kTwoPi);
      A[q] = float(side * (s.psi - base));
      double next = s.psi;
      if (q + 1 < n) {
        const PathSample& s2 = all[keep[q + 1]];
        const double dt = s2.t - s.t;
        if (s2.face == s.face) {
          next = s2.psi;
          if (dt > 0) rate = (s2.psi - s.psi) / dt;
        } else {
          // The next frame's x-axis seen in this frame; the branch nearest the expected turn.
          const Vec3 e2 = frames.x_axis(s2.face), f1 = frames.y_axis(s.face);
          const double delta = std::atan2(dot(e2, f1), dot(e2, e));
          next = s2.psi + delta;
          const double expected = s.psi + rate * dt;
          next += kTwoPi * std::round((expected - next) / kTwoPi);
        }
      }
      B[q] = float(side * (next - base));
    }
    const std::string id = "gg-path" + std::to_string(k);
    append_data(data, id + "-p", P.data(), P.size() * 4);
    append_data(data, id + "-n", N.data(), N.size() * 4);
    append_data(data, id + "-e", E.data(), E.size() * 4);
    append_data(data, id + "-a", A.data(), A.size() * 4);
    append_data(data, id + "-b", B.data(), B.size() * 4);
    append_data(data, id + "-t", T.data(), T.size() * 8);
    jpaths.push_back({{"name", paths[k].name},
                      {"samples", n},
                      {"samples_in_file", all.size()},
                      {"color", kPathColors[k % (sizeof kPathColors / sizeof *kPathColors)]}});
  }
  meta["paths"] = jpaths;

  nlohmann::json importmap = {{"imports",
                               {{"three", data_url_js(three_module_source())},
                                {"three/addons/controls/OrbitControls.js", data_url_js(orbit_controls_source())}}}};
  std::string html;
  html.reserve(data.size() + pos.size() * 6 + idx.size() * 6 + colours.size() * 2 + 2000000);
  html += kPageHead;
  html += "<script type=\"importmap\">" + importmap.dump() + "</script>\n";
  html += kPageBody;
  // </ cannot close the element from inside a JSON string: dump escapes nothing there, so
  // replace "</" by "<\/" (same JSON value).
  std::string m = meta.dump();
  for (std::size_t i = m.find("</"); i != std::string::npos; i = m.find("</", i + 3)) m.replace(i, 2, "<\\/");
  html += "<script type=\"application/json\" id=\"gg-meta\">" + m + "</script>\n";
  append_data(html, "gg-positions", pos.data(), pos.size() * 4);
  append_data(html, "gg-indices", idx.data(), idx.size() * 4);
  if (!colours.empty()) append_data(html, "gg-colors", colours.data(), colours.size());
  html += data;
  html += kPageScript;
  html += "</body></html>\n";
  return html;
}

std::size_t write_view_page(const std::filesystem::path& out, const HalfedgeMesh& mesh,
                            const std::vector<ViewPath>& paths, const ViewOptions& options) {
  const std::string html = view_page_html(mesh, paths, options);
  write_file_atomically(out, html);
  return html.size();
}

}  // namespace gg::view
