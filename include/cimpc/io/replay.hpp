#pragma once

// replay.html: a standalone 3-D replay of a closed-loop run that opens from file:// with no
// server and no network. The page holds three things inline:
//   1. the run as JSON (<script type="application/json" id="cimpc-replay-data">): world
//      positions of every body origin and contact-sphere centre per frame, the base
//      orientation, which spheres touch, and the environment; computed here in C++ by forward
//      kinematics, so the page does no kinematics;
//   2. three.js with OrbitControls as one classic (non-module) script, defining window.THREE:
//      the bundle tools/replay/build.sh makes with esbuild from the npm packages pinned in
//      tools/replay/package-lock.json (three >= r160 ships ES modules only);
//   3. the page's own HTML, CSS and JavaScript, kept below as raw string literals. A template
//      file read at run time would need installing next to the headers and a way to find it
//      from any program; as literals the header-only library stays self-contained, and the
//      page is small enough (a few kB) to read and edit here.
// The page sets window.cimpcReplayReady = true and <body data-ready="true"> once the scene is
// built and the first frame rendered (data-ready="error" and data-error="..." on failure).
// <body data-frame="k"> is the frame shown. URL query: ?t=SECONDS starts there, ?paused starts
// paused, ?speed=X sets the speed.
//
// Frame layout (version 1): frames[k] = {"t": time, "q": base quaternion [x, y, z, w] (three.js
// order), "p": [x, y, z] of every point, "c": indices of the spheres in contact}; points are the
// origins of bodies 1..nbodies-1 followed by the centres of the model's contact spheres. The
// segments drawn ("links") are index pairs into the points: parent -> child body origins, and
// body origin -> each of its contact spheres.

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/contact/environment.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/multibody/model.hpp"
#include "cimpc/sim/closed_loop.hpp"

namespace cimpc::io {

struct ReplayOptions {
  /// The three.js bundle (one classic script defining window.THREE with THREE.OrbitControls);
  /// achilles_walk gets tools/replay/dist/cimpc-three.js as the compile definition
  /// CIMPC_REPLAY_JS. Read only when three_js_source is empty.
  std::string three_js_path;
  /// The bundle's text itself, used instead of three_js_path when non-empty.
  std::string three_js_source;
  double fps = 50.0;                     ///< frames per second of simulated time (log: 100 Hz)
  double contact_force_threshold = 1.0;  ///< [N] a sphere is lit when |f| is above
  int decimals = 4;                      ///< of positions [m] and quaternions (0.1 mm)
  std::string title = "cimpc replay";    ///< page title and heading
  std::string subtitle;                  ///< optional line under the title (e.g. the summary)
};

namespace replay_internal {

inline void replay_number(std::string& out, double x, int decimals) {
  if (!std::isfinite(x)) {
    out += "null";
    return;
  }
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x, std::chars_format::fixed, decimals);
  std::string s(buf, r.ptr);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  out += s;
}

/// JSON string; '<', '>' and '&' as \u escapes so that no "</script" can end the data block.
inline void replay_string(std::string& out, const std::string& text) {
  out += '"';
  for (const char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || c == '<' || c == '>' || c == '&') {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  out += '"';
}

inline std::string replay_html_escape(const std::string& text) {
  std::string e;
  for (const char c : text) {
    if (c == '&') e += "&amp;";
    else if (c == '<') e += "&lt;";
    else if (c == '>') e += "&gt;";
    else if (c == '"') e += "&quot;";
    else e += c;
  }
  return e;
}

/// A classic script may not contain "</script" (ends the element) nor "<!--" (switches the
/// HTML tokenizer into its escaped state). Both can only stand inside JavaScript strings,
/// regular expressions or comments, where "<\/" and "<\!" mean the same.
inline std::string replay_script_safe(std::string js) {
  std::string out;
  out.reserve(js.size());
  for (std::size_t i = 0; i < js.size(); ++i) {
    out += js[i];
    if (js[i] != '<' || i + 1 >= js.size()) continue;
    if (js[i + 1] == '!' && js.compare(i + 1, 3, "!--") == 0) {
      out += '\\';
    } else if (js[i + 1] == '/' && i + 7 < js.size()) {
      std::string tag = js.substr(i + 2, 6);
      std::transform(tag.begin(), tag.end(), tag.begin(),
                     [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); });
      if (tag == "script") out += '\\';
    }
  }
  return out;
}

inline void replay_vec(std::string& out, const Eigen::Vector3d& v, int decimals) {
  out += '[';
  for (int i = 0; i < 3; ++i) {
    if (i) out += ',';
    replay_number(out, v[i], decimals);
  }
  out += ']';
}

/// [x, y, z, w], the order of THREE.Quaternion.
inline void replay_quat(std::string& out, const Eigen::Matrix3d& R, int decimals) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  out += '[';
  for (int i = 0; i < 4; ++i) {
    if (i) out += ',';
    replay_number(out, q.coeffs()[i], decimals);
  }
  out += ']';
}

// ---- the page (see the comment at the top for why it is kept here) ----

inline constexpr const char* kReplayCss = R"CSS(
html, body { margin: 0; height: 100%; overflow: hidden; background: #dfe6ee; font: 13px sans-serif; }
#view { position: absolute; inset: 0; }
#ui { position: absolute; left: 8px; right: 8px; bottom: 8px; display: flex; gap: 8px;
      align-items: center; background: rgba(255,255,255,0.85); border-radius: 6px; padding: 6px 10px; }
#ui input[type=range] { flex: 1; }
#ui button { min-width: 4.5em; }
#time { font-variant-numeric: tabular-nums; min-width: 9em; }
#info { position: absolute; left: 8px; top: 8px; background: rgba(255,255,255,0.85);
        border-radius: 6px; padding: 6px 10px; max-width: 70%; }
#info h1 { font-size: 15px; margin: 0 0 2px 0; }
#error { color: #b00; white-space: pre-wrap; }
)CSS";

inline constexpr const char* kReplayBodyUi = R"HTML(
<div id="view"></div>
<div id="info"><h1 id="title"></h1><div id="subtitle"></div>
<div>drag: orbit, right-drag: pan, wheel: zoom, space: play/pause, arrows: step</div>
<div id="error"></div></div>
<div id="ui">
<button id="play" type="button">Pause</button>
<input id="slider" type="range" min="0" max="0" step="1" value="0" aria-label="time">
<span id="time"></span>
<label>speed <select id="speed">
<option value="0.1">0.1x</option><option value="0.25">0.25x</option><option value="0.5">0.5x</option>
<option value="1" selected>1x</option><option value="2">2x</option><option value="4">4x</option>
</select></label>
<label><input id="follow" type="checkbox" checked> follow</label>
</div>
)HTML";

inline constexpr const char* kReplayScript = R"JS(
(function () {
  'use strict';
  const body = document.body;
  function fail(e) {
    body.dataset.ready = 'error';
    body.dataset.error = String(e && e.message ? e.message : e);
    document.getElementById('error').textContent = 'replay failed: ' + body.dataset.error;
    window.cimpcReplayReady = false;
  }
  try {
    if (typeof THREE === 'undefined' || !THREE.WebGLRenderer || !THREE.OrbitControls)
      throw new Error('three.js bundle missing (window.THREE with OrbitControls)');
    const D = JSON.parse(document.getElementById('cimpc-replay-data').textContent);
    const frames = D.frames, nf = frames.length, np = D.points.length;
    document.title = D.title;
    document.getElementById('title').textContent = D.title;
    document.getElementById('subtitle').textContent = D.subtitle;
    body.dataset.frames = String(nf);

    const renderer = new THREE.WebGLRenderer({ antialias: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(window.innerWidth, window.innerHeight);
    renderer.shadowMap.enabled = true;
    document.getElementById('view').appendChild(renderer.domElement);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xdfe6ee);
    const camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight, 0.02, 500);
    camera.up.set(0, 0, 1);  // z up, as in the simulator
    scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 2.0);
    sun.castShadow = true;
    sun.shadow.mapSize.set(1024, 1024);
    Object.assign(sun.shadow.camera, { left: -2, right: 2, top: 2, bottom: -2, near: 0.1, far: 20 });
    scene.add(sun, sun.target);

    const v3 = (a) => new THREE.Vector3(a[0] || 0, a[1] || 0, a[2] || 0);
    const zAxis = new THREE.Vector3(0, 0, 1), yAxis = new THREE.Vector3(0, 1, 0);
    const first = frames[0].p;
    const start = v3(first.slice(0, 3));

    // environment: half-spaces as large planes with 0.5 m checkers, boxes, spheres
    const tiles = document.createElement('canvas');
    tiles.width = tiles.height = 64;
    const g2 = tiles.getContext('2d');
    g2.fillStyle = '#c3cbb0';
    g2.fillRect(0, 0, 64, 64);
    g2.fillStyle = '#a9b394';
    g2.fillRect(0, 0, 32, 32);
    g2.fillRect(32, 32, 32, 32);
    const checker = new THREE.CanvasTexture(tiles);
    checker.wrapS = checker.wrapT = THREE.RepeatWrapping;
    checker.repeat.set(100, 100);  // 100 m plane, 1 m per texture repeat
    checker.anisotropy = renderer.capabilities.getMaxAnisotropy();
    checker.colorSpace = THREE.SRGBColorSpace;
    const envMat = new THREE.MeshStandardMaterial({ map: checker, roughness: 0.95 });
    for (const h of D.env.half_spaces) {
      const n = v3(h.n).normalize();
      const plane = new THREE.Mesh(new THREE.PlaneGeometry(100, 100), envMat);
      plane.quaternion.setFromUnitVectors(zAxis, n);
      // centred under the start; whole metres in x and y, so the checkers line up with the axes
      const c = new THREE.Vector3(Math.round(start.x), Math.round(start.y), Math.round(start.z));
      plane.position.copy(c.addScaledVector(n, h.h - n.dot(c)));
      plane.receiveShadow = true;
      scene.add(plane);
    }
    const solidMat = new THREE.MeshStandardMaterial({ color: 0x9a8f80, roughness: 0.8 });
    for (const b of D.env.boxes) {
      const m = new THREE.Mesh(new THREE.BoxGeometry(2 * b.half[0], 2 * b.half[1], 2 * b.half[2]), solidMat);
      m.position.copy(v3(b.p));
      m.quaternion.set(b.q[0], b.q[1], b.q[2], b.q[3]);
      m.castShadow = m.receiveShadow = true;
      scene.add(m);
    }
    for (const s of D.env.spheres) {
      const m = new THREE.Mesh(new THREE.SphereGeometry(s.r, 32, 16), solidMat);
      m.position.copy(v3(s.p));
      m.castShadow = m.receiveShadow = true;
      scene.add(m);
    }

    // robot: a cylinder per link, a small ball per joint, the contact spheres, the torso box
    const linkMat = new THREE.MeshStandardMaterial({ color: 0x4a6fa5, roughness: 0.5, metalness: 0.1 });
    const jointMat = new THREE.MeshStandardMaterial({ color: 0x2d3e55, roughness: 0.6 });
    const offMat = new THREE.MeshStandardMaterial({ color: 0x333333, roughness: 0.7 });
    const onMat = new THREE.MeshStandardMaterial({ color: 0xff7a1a, emissive: 0xff5a00, emissiveIntensity: 0.8 });
    const cyl = new THREE.CylinderGeometry(D.link_radius, D.link_radius, 1, 16);
    const links = D.links.map(() => {
      const m = new THREE.Mesh(cyl, linkMat);
      m.castShadow = true;
      scene.add(m);
      return m;
    });
    const ball = new THREE.SphereGeometry(1.25 * D.link_radius, 16, 8);
    const joints = D.bodies.map(() => {
      const m = new THREE.Mesh(ball, jointMat);
      m.castShadow = true;
      scene.add(m);
      return m;
    });
    const spheres = D.spheres.map((s) => {
      const m = new THREE.Mesh(new THREE.SphereGeometry(s.radius, 24, 12), offMat);
      m.castShadow = true;
      scene.add(m);
      return m;
    });
    let torso = null;
    if (D.torso) {
      const t = D.torso;
      torso = new THREE.Group();
      const box = new THREE.Mesh(new THREE.BoxGeometry(2 * t.half[0], 2 * t.half[1], 2 * t.half[2]),
        new THREE.MeshStandardMaterial({ color: 0x7f97bd, roughness: 0.6, transparent: true, opacity: 0.85 }));
      box.position.copy(v3(t.centre));
      box.castShadow = true;
      torso.add(box);
      scene.add(torso);
    }

    const pts = new Array(np);
    for (let i = 0; i < np; ++i) pts[i] = new THREE.Vector3();
    const dir = new THREE.Vector3();
    function show(k) {
      const f = frames[k], p = f.p;
      for (let i = 0; i < np; ++i) pts[i].set(p[3 * i] || 0, p[3 * i + 1] || 0, p[3 * i + 2] || 0);
      D.links.forEach((ab, i) => {
        const a = pts[ab[0]], b = pts[ab[1]], m = links[i];
        dir.subVectors(b, a);
        const len = dir.length();
        m.visible = len > 1e-6;
        if (!m.visible) return;
        m.position.addVectors(a, b).multiplyScalar(0.5);
        m.quaternion.setFromUnitVectors(yAxis, dir.divideScalar(len));
        m.scale.set(1, len, 1);
      });
      joints.forEach((m, i) => m.position.copy(pts[i]));
      const lit = new Set(f.c);
      spheres.forEach((m, i) => {
        m.position.copy(pts[D.bodies.length + i]);
        m.material = lit.has(i) ? onMat : offMat;
      });
      if (torso) {
        torso.position.copy(pts[0]);
        torso.quaternion.set(f.q[0], f.q[1], f.q[2], f.q[3]);
      }
    }

    // camera: OrbitControls around the base, dragged along with it while "follow" is on
    const controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.enableDamping = false;
    const aim = new THREE.Vector3(0, 0, -0.35);  // from the base origin to mid-height
    controls.target.copy(start).add(aim);
    camera.position.copy(controls.target).add(new THREE.Vector3(1.0, -3.2, 0.45));
    controls.update();
    function follow() {
      const base = pts[0];
      if (document.getElementById('follow').checked) {
        const delta = base.clone().add(aim).sub(controls.target);
        camera.position.add(delta);
        controls.target.add(delta);
        controls.update();
      }
      sun.position.copy(base).add(new THREE.Vector3(2, -3, 5));
      sun.target.position.copy(base);
    }

    const slider = document.getElementById('slider'), playBtn = document.getElementById('play');
    const timeLabel = document.getElementById('time'), speedSel = document.getElementById('speed');
    slider.max = String(nf - 1);
    const params = new URLSearchParams(window.location.search);
    let playing = !params.has('paused');
    let time = 0;  // seconds since the first frame
    const t0 = frames[0].t, tEnd = frames[nf - 1].t - t0;
    if (params.has('t')) time = Math.min(Math.max(parseFloat(params.get('t')) - t0 || 0, 0), tEnd);
    if (params.has('speed')) speedSel.value = params.get('speed');
    let current = -1;
    function draw() {
      const k = Math.min(nf - 1, Math.max(0, Math.round(time * D.fps)));
      if (k !== current) {
        current = k;
        show(k);
        slider.value = String(k);
        body.dataset.frame = String(k);
        timeLabel.textContent = 't = ' + frames[k].t.toFixed(2) + ' / ' + frames[nf - 1].t.toFixed(2) + ' s';
      }
      follow();
      renderer.render(scene, camera);
    }
    function setPlaying(on) {
      playing = on;
      if (on && time >= tEnd) time = 0;
      playBtn.textContent = on ? 'Pause' : 'Play';
    }
    playBtn.addEventListener('click', () => setPlaying(!playing));
    slider.addEventListener('input', () => { time = parseInt(slider.value, 10) / D.fps; setPlaying(false); draw(); });
    window.addEventListener('keydown', (e) => {
      if (e.target && e.target.tagName === 'SELECT') return;
      if (e.code === 'Space') { setPlaying(!playing); e.preventDefault(); }
      else if (e.code === 'ArrowRight' || e.code === 'ArrowLeft') {
        time = Math.min(Math.max(time + (e.code === 'ArrowRight' ? 1 : -1) / D.fps, 0), tEnd);
        setPlaying(false);
        draw();
        e.preventDefault();
      }
    });
    window.addEventListener('resize', () => {
      camera.aspect = window.innerWidth / window.innerHeight;
      camera.updateProjectionMatrix();
      renderer.setSize(window.innerWidth, window.innerHeight);
      draw();
    });
    setPlaying(playing);
    draw();
    window.cimpcReplayReady = true;
    body.dataset.ready = 'true';
    let last = performance.now();
    function loop(now) {
      const dt = Math.min(0.1, (now - last) / 1000);
      last = now;
      if (playing) {
        time += dt * parseFloat(speedSel.value);
        if (time >= tEnd) { time = tEnd; setPlaying(false); }
      }
      draw();
      requestAnimationFrame(loop);
    }
    requestAnimationFrame(loop);
  } catch (e) {
    fail(e);
  }
})();
)JS";

}  // namespace replay_internal

/// The replay's data block (JSON, layout at the top of this file): the run sampled at
/// options.fps, nearest log row per frame. Throws cimpc::Error when the log is empty or does
/// not match the model.
inline std::string replay_data_json(const Model& model, const Environment& environment,
                                    const sim::RunResult& run, const ReplayOptions& options = {}) {
  using replay_internal::replay_number;
  using replay_internal::replay_quat;
  using replay_internal::replay_string;
  using replay_internal::replay_vec;
  if (run.log.empty()) throw Error("replay: the run has no log rows");
  if (!(options.fps > 0) || !std::isfinite(options.fps)) throw Error("replay: fps must be > 0");
  if (model.nbodies < 2) throw Error("replay: the model has no bodies");
  const int ns = static_cast<int>(model.contact_spheres.size());
  for (const auto& row : run.log) {
    if (row.q.size() != model.nq || static_cast<int>(row.contact_force_W.size()) != ns) {
      std::ostringstream what;
      what << "replay: a log row (t = " << row.t << ") has " << row.q.size() << " positions and "
           << row.contact_force_W.size() << " contact forces, the model " << model.nq << " and " << ns;
      throw Error(what.str());
    }
  }
  const int nb = model.nbodies - 1;  // bodies 1..nbodies-1 are points 0..nb-1
  const int d = options.decimals;
  std::string out;
  out.reserve(4096);
  out += "{\"version\":1,\"title\":";
  replay_string(out, options.title);
  out += ",\"subtitle\":";
  replay_string(out, options.subtitle);
  out += ",\"fps\":";
  replay_number(out, options.fps, 6);
  out += ",\"link_radius\":0.018,\"bodies\":[";
  for (int b = 1; b < model.nbodies; ++b) {
    if (b > 1) out += ',';
    out += "{\"name\":";
    replay_string(out, model.body_names[b]);
    out += ",\"parent\":" + std::to_string(model.parent[b] - 1) + "}";
  }
  out += "],\"spheres\":[";
  for (int s = 0; s < ns; ++s) {
    const auto& sphere = model.contact_spheres[s];
    if (s) out += ',';
    out += "{\"name\":";
    replay_string(out, sphere.name);
    out += ",\"body\":" + std::to_string(sphere.body - 1) + ",\"radius\":";
    replay_number(out, sphere.radius, 6);
    out += '}';
  }
  out += "],\"points\":[";
  for (int b = 1; b < model.nbodies; ++b) {
    if (b > 1) out += ',';
    replay_string(out, model.body_names[b]);
  }
  for (int s = 0; s < ns; ++s) {
    out += ',';
    replay_string(out, model.contact_spheres[s].name);
  }
  // segments: parent -> child origins, body origin -> its contact spheres (none of length 0)
  out += "],\"links\":[";
  bool first_link = true;
  auto link = [&](int a, int b) {
    if (!first_link) out += ',';
    first_link = false;
    out += '[' + std::to_string(a) + ',' + std::to_string(b) + ']';
  };
  for (int b = 2; b < model.nbodies; ++b)
    if (model.parent[b] >= 1 && model.X_PJ[b].p.norm() > 1e-6) link(model.parent[b] - 1, b - 1);
  for (int s = 0; s < ns; ++s) {
    const auto& sphere = model.contact_spheres[s];
    if (sphere.body >= 1 && sphere.p_BC.norm() > 1e-6) link(sphere.body - 1, nb + s);
  }
  out += ']';
  // torso: the box around the base origin and the joint origins of its children (base frame)
  if (!model.children[1].empty()) {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    for (const int c : model.children[1]) {
      lo = lo.cwiseMin(model.X_PJ[c].p);
      hi = hi.cwiseMax(model.X_PJ[c].p);
    }
    const Eigen::Vector3d half = (0.5 * (hi - lo)).cwiseMax(0.05);
    out += ",\"torso\":{\"centre\":";
    replay_vec(out, 0.5 * (lo + hi), d);
    out += ",\"half\":";
    replay_vec(out, half, d);
    out += '}';
  }
  out += ",\"env\":{\"half_spaces\":[";
  for (std::size_t i = 0; i < environment.half_spaces.size(); ++i) {
    const auto& h = environment.half_spaces[i];
    if (i) out += ',';
    out += "{\"name\":";
    replay_string(out, h.name);
    out += ",\"n\":";
    replay_vec(out, h.n, 6);
    out += ",\"h\":";
    replay_number(out, h.h, 6);
    out += '}';
  }
  out += "],\"boxes\":[";
  for (std::size_t i = 0; i < environment.boxes.size(); ++i) {
    const auto& b = environment.boxes[i];
    if (i) out += ',';
    out += "{\"name\":";
    replay_string(out, b.name);
    out += ",\"p\":";
    replay_vec(out, b.p_WO, 6);
    out += ",\"q\":";
    replay_quat(out, b.R_WO, 6);
    out += ",\"half\":";
    replay_vec(out, b.half_extents, 6);
    out += '}';
  }
  out += "],\"spheres\":[";
  for (std::size_t i = 0; i < environment.spheres.size(); ++i) {
    const auto& s = environment.spheres[i];
    if (i) out += ',';
    out += "{\"name\":";
    replay_string(out, s.name);
    out += ",\"p\":";
    replay_vec(out, s.p_WO, 6);
    out += ",\"r\":";
    replay_number(out, s.radius, 6);
    out += '}';
  }
  out += "]},\"frames\":[\n";

  Data data(model);
  const double t0 = run.log.front().t, t_end = run.log.back().t;
  const int num_frames = static_cast<int>(std::floor((t_end - t0) * options.fps + 1e-6)) + 1;
  std::size_t row = 0;
  const double threshold_sq = options.contact_force_threshold * options.contact_force_threshold;
  for (int k = 0; k < num_frames; ++k) {
    const double t = t0 + k / options.fps;
    // the log row nearest to t (rows are sorted by time)
    while (row + 1 < run.log.size() && std::abs(run.log[row + 1].t - t) <= std::abs(run.log[row].t - t)) ++row;
    const sim::LogRow& r = run.log[row];
    Eigen::VectorXd q = r.q;
    if (model.joint_type[1] == JointType::kFree && q.head<4>().norm() > 0) q.head<4>().normalize();
    forward_kinematics(model, data, q);
    if (k) out += ",\n";
    out += "{\"t\":";
    replay_number(out, r.t, 4);
    out += ",\"q\":";
    replay_quat(out, data.X_WB[1].R, d);
    out += ",\"p\":[";
    for (int b = 1; b < model.nbodies; ++b) {
      for (int i = 0; i < 3; ++i) {
        if (b > 1 || i) out += ',';
        replay_number(out, data.X_WB[b].p[i], d);
      }
    }
    for (int s = 0; s < ns; ++s) {
      const auto& sphere = model.contact_spheres[s];
      const Eigen::Vector3d c = data.X_WB[sphere.body].act_point(sphere.p_BC);
      for (int i = 0; i < 3; ++i) {
        out += ',';
        replay_number(out, c[i], d);
      }
    }
    out += "],\"c\":[";
    bool first_contact = true;
    for (int s = 0; s < ns; ++s) {
      if (!(r.contact_force_W[s].squaredNorm() > threshold_sq)) continue;
      if (!first_contact) out += ',';
      first_contact = false;
      out += std::to_string(s);
    }
    out += "]}";
  }
  out += "\n]}";
  return out;
}

/// The whole page as text (see write_replay_html).
inline std::string make_replay_html(const Model& model, const Environment& environment,
                                    const sim::RunResult& run, const ReplayOptions& options = {}) {
  std::string three = options.three_js_source;
  if (three.empty()) {
    if (options.three_js_path.empty())
      throw Error("replay: no three.js bundle given (ReplayOptions::three_js_path or three_js_source)");
    std::ifstream in(options.three_js_path, std::ios::binary);
    if (!in) {
      throw Error("replay: cannot read the three.js bundle '" + options.three_js_path +
                  "' (built by tools/replay/build.sh, run by scripts/setup.sh; needs node and npm)");
    }
    std::ostringstream text;
    text << in.rdbuf();
    three = text.str();
    if (three.empty()) throw Error("replay: the three.js bundle '" + options.three_js_path + "' is empty");
  }
  const std::string data = replay_data_json(model, environment, run, options);
  std::string html;
  html.reserve(data.size() + three.size() + 16384);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>";
  html += replay_internal::replay_html_escape(options.title);
  html += "</title>\n<style>";
  html += replay_internal::kReplayCss;
  html += "</style>\n</head>\n<body data-ready=\"false\">";
  html += replay_internal::kReplayBodyUi;
  html += "<script type=\"application/json\" id=\"cimpc-replay-data\">\n";
  html += data;
  html += "\n</script>\n<script>\n";
  html += replay_internal::replay_script_safe(std::move(three));
  html += "\n</script>\n<script>";
  html += replay_internal::kReplayScript;
  html += "</script>\n</body>\n</html>\n";
  return html;
}

/// Writes replay.html: a standalone 3-D replay of the run (no server, no network), with the
/// links drawn from the model, contact spheres lit above options.contact_force_threshold,
/// the environment, play/pause, a time slider, a speed choice and a camera following the
/// base. Throws cimpc::Error naming the path when the bundle cannot be read or the file
/// cannot be written.
inline void write_replay_html(const std::string& path, const Model& model,
                              const Environment& environment, const sim::RunResult& run,
                              const ReplayOptions& options = {}) {
  const std::string html = make_replay_html(model, environment, run, options);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error("replay: cannot write '" + path + "'");
  out.write(html.data(), static_cast<std::streamsize>(html.size()));
  out.close();
  if (!out) throw Error("replay: cannot write '" + path + "' (write failed)");
}

}  // namespace cimpc::io
