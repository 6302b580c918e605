// Entry of the replay bundle: three.js (ES modules since r160) and OrbitControls, bundled by
// esbuild into one IIFE file that replay.html inlines and that exposes them as window.THREE.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

globalThis.THREE = Object.assign({}, THREE, { OrbitControls, CIMPC_BUNDLE: 1 });
