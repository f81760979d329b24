// Loads a .glb with three.js' GLTFLoader in headless Chromium (Debian's /usr/bin/chromium driven by
// playwright-core), plays its first animation with an AnimationMixer and samples it:
//   node three-check.mjs FILE.glb TIMES OUT.json [SCREENSHOT.png]
// TIMES: comma-separated seconds. OUT.json: {"three": version, "morphTargets": n, "samples": [
//   {"time", "morph": {name: influence}, "bones": {name: [x, y, z, w] local quaternion},
//    "vertices": [x0, y0, z0, ...] (CPU skinning: SkinnedMesh.getVertexPosition)}]}.
// The page is served from 127.0.0.1 by a tiny HTTP server (this folder's node_modules and the
// file); nothing else is reached.
import { createServer } from 'node:http';
import { readFileSync, writeFileSync, existsSync } from 'node:fs';
import { dirname, join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const [file, timesArg, out, screenshot] = process.argv.slice(2);
if (!file || !timesArg || !out) {
  console.error('usage: node three-check.mjs FILE.glb TIMES OUT.json [SCREENSHOT.png]');
  process.exit(2);
}
const times = timesArg.split(',').map(Number);
const here = dirname(fileURLToPath(import.meta.url));
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
if (!existsSync(chromiumPath)) {
  console.error(`three-check: ${chromiumPath} not found: install it with 'apt-get install -y chromium' (scripts/setup.sh)`);
  process.exit(3);
}

const page = `<!doctype html><html><head><meta charset="utf-8">
<script type="importmap">{"imports": {"three": "/node_modules/three/build/three.module.js",
  "three/addons/": "/node_modules/three/examples/jsm/"}}</script></head>
<body style="margin:0;background:#222"><script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
window.check = async (times, render) => {
  const gltf = await new GLTFLoader().loadAsync('/model.glb');
  const scene = gltf.scene;
  let mesh = null;
  scene.traverse((o) => { if (o.isSkinnedMesh) mesh = o; });
  if (!mesh) throw new Error('no skinned mesh in the file');
  if (gltf.animations.length !== 1) throw new Error('expected one animation, got ' + gltf.animations.length);
  const mixer = new THREE.AnimationMixer(scene);
  mixer.clipAction(gltf.animations[0]).play();
  const bones = mesh.skeleton.bones;
  const samples = [];
  const v = new THREE.Vector3();
  const count = mesh.geometry.attributes.position.count;
  for (const t of times) {
    mixer.setTime(t);
    scene.updateMatrixWorld(true);
    const morph = {};
    for (const [name, i] of Object.entries(mesh.morphTargetDictionary || {})) morph[name] = mesh.morphTargetInfluences[i];
    const q = {};
    for (const b of bones) q[b.name] = b.quaternion.toArray();
    const vertices = new Array(count * 3);
    for (let i = 0; i < count; ++i) {
      mesh.getVertexPosition(i, v);
      vertices[3 * i] = v.x; vertices[3 * i + 1] = v.y; vertices[3 * i + 2] = v.z;
    }
    samples.push({ time: t, morph, bones: q, vertices });
  }
  const result = { three: THREE.REVISION, morphTargets: (mesh.geometry.morphAttributes.position || []).length,
                   duration: gltf.animations[0].duration, samples, webgl: null };
  if (render) {
    try {
      const renderer = new THREE.WebGLRenderer({ antialias: true });
      renderer.setSize(480, 480);
      document.body.appendChild(renderer.domElement);
      const camera = new THREE.PerspectiveCamera(22, 1, 0.05, 10);
      camera.position.set(0.25, 0.02, 0.85);
      camera.lookAt(0, -0.03, 0);
      scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 1.5));
      const key = new THREE.DirectionalLight(0xffffff, 2.0);
      key.position.set(-1, 1, 2);
      scene.add(key);
      renderer.render(scene, camera);
      result.webgl = true;
    } catch (e) {
      result.webgl = String(e);
    }
  }
  return result;
};
window.ready = true;
</script></body></html>`;

const types = { '.js': 'text/javascript', '.mjs': 'text/javascript', '.html': 'text/html', '.glb': 'model/gltf-binary' };
const server = createServer((req, res) => {
  const url = decodeURIComponent(new URL(req.url, 'http://127.0.0.1').pathname);
  let body = null, type = 'application/octet-stream';
  if (url === '/' || url === '/index.html') {
    body = page;
    type = types['.html'];
  } else if (url === '/model.glb') {
    body = readFileSync(file);
    type = types['.glb'];
  } else if (url.startsWith('/node_modules/three/')) {
    const path = normalize(join(here, url));
    if (path.startsWith(join(here, 'node_modules', 'three')) && existsSync(path)) {
      body = readFileSync(path);
      type = types[path.slice(path.lastIndexOf('.'))] || type;
    }
  }
  if (url === '/favicon.ico') {
    res.writeHead(204);
    res.end();
    return;
  }
  if (body === null) {
    res.writeHead(404);
    res.end();
    return;
  }
  res.writeHead(200, { 'content-type': type });
  res.end(body);
});
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const port = server.address().port;

const browser = await chromium.launch({
  executablePath: chromiumPath,
  headless: true,
  timeout: 90000,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--use-angle=swiftshader',
         '--enable-unsafe-swiftshader'],
});
let status = 0;
try {
  const tab = await browser.newPage({ viewport: { width: 480, height: 480 } });
  const errors = [];
  tab.on('pageerror', (e) => errors.push(String(e)));
  tab.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await tab.goto(`http://127.0.0.1:${port}/index.html`);
  await tab.waitForFunction(() => window.ready === true, null, { timeout: 60000 });
  const result = await tab.evaluate(([t, r]) => window.check(t, r), [times, Boolean(screenshot)]);
  result.pageErrors = errors;
  writeFileSync(out, JSON.stringify(result));
  if (screenshot && result.webgl === true) await tab.screenshot({ path: screenshot });
  console.log(`three-check: three r${result.three}, ${result.morphTargets} morph targets, ${result.samples.length} samples, webgl ${result.webgl}`);
} catch (e) {
  console.error('three-check: ' + (e && e.stack ? e.stack : e));
  status = 1;
} finally {
  await browser.close();
  server.close();
}
process.exit(status);
