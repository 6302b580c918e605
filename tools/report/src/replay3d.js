// The 3-D replay: links, joints, contact spheres (lit when in contact), the torso box and the
// environment, drawn with three.js from positions computed in C++ (the page does no
// kinematics). Frame layout: see include/cimpc/io/replay.hpp.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export function createReplay(container, R) {
  const frames = R.frames, np = R.points.length;
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.shadowMap.enabled = true;
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdfe6ee);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.02, 500);
  camera.up.set(0, 0, 1);  // z up, as in the simulator
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 2.0);
  sun.castShadow = true;
  sun.shadow.mapSize.set(1024, 1024);
  Object.assign(sun.shadow.camera, { left: -2, right: 2, top: 2, bottom: -2, near: 0.1, far: 20 });
  scene.add(sun, sun.target);

  const v3 = (a) => new THREE.Vector3(a[0] || 0, a[1] || 0, a[2] || 0);
  const zAxis = new THREE.Vector3(0, 0, 1), yAxis = new THREE.Vector3(0, 1, 0);
  const start = v3(frames[0].p.slice(0, 3));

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
  for (const h of R.env.half_spaces) {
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
  for (const b of R.env.boxes) {
    const m = new THREE.Mesh(new THREE.BoxGeometry(2 * b.half[0], 2 * b.half[1], 2 * b.half[2]), solidMat);
    m.position.copy(v3(b.p));
    m.quaternion.set(b.q[0], b.q[1], b.q[2], b.q[3]);
    m.castShadow = m.receiveShadow = true;
    scene.add(m);
  }
  for (const s of R.env.spheres) {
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
  const cyl = new THREE.CylinderGeometry(R.link_radius, R.link_radius, 1, 16);
  const addMesh = (geometry, material) => {
    const m = new THREE.Mesh(geometry, material);
    m.castShadow = true;
    scene.add(m);
    return m;
  };
  const links = R.links.map(() => addMesh(cyl, linkMat));
  const ball = new THREE.SphereGeometry(1.25 * R.link_radius, 16, 8);
  const joints = R.bodies.map(() => addMesh(ball, jointMat));
  const spheres = R.spheres.map((s) => addMesh(new THREE.SphereGeometry(s.radius, 24, 12), offMat));
  let torso = null;
  if (R.torso) {
    const t = R.torso;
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
    R.links.forEach((ab, i) => {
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
      m.position.copy(pts[R.bodies.length + i]);
      m.material = lit.has(i) ? onMat : offMat;
    });
    if (torso) {
      torso.position.copy(pts[0]);
      torso.quaternion.set(f.q[0], f.q[1], f.q[2], f.q[3]);
    }
  }

  // camera: OrbitControls around the base, dragged along with it while `follow` is on
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  const aim = new THREE.Vector3(0, 0, R.camera_aim_z === undefined ? -0.35 : R.camera_aim_z);
  controls.target.copy(start).add(aim);
  const dist = R.camera_distance || 3.4;
  camera.position.copy(controls.target).add(new THREE.Vector3(0.3 * dist, -0.94 * dist, 0.13 * dist));
  controls.update();
  function follow(on) {
    const base = pts[0];
    if (on) {
      const delta = base.clone().add(aim).sub(controls.target);
      camera.position.add(delta);
      controls.target.add(delta);
      controls.update();
    }
    sun.position.copy(base).add(new THREE.Vector3(2, -3, 5));
    sun.target.position.copy(base);
  }
  function resize() {
    const w = Math.max(1, container.clientWidth), h = Math.max(1, container.clientHeight);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    renderer.setSize(w, h);
  }
  resize();
  return {
    show,
    render(followBase) {
      follow(followBase);
      renderer.render(scene, camera);
    },
    resize,
  };
}
